#include "rescue_slam/rfid_slam_graph.h"

#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include "rescue_slam/dead_reckoning.h"
#include "rescue_common/se2.h"

namespace rescue_slam {

using rescue_common::composePose;

void RfidSlamGraph::addAgent(const std::string& agent, const Eigen::Vector3d& start, bool human) {
  if (agents_.count(agent)) return;
  const int id = static_cast<int>(vertices_.size());
  vertices_.push_back(RfidVertex{id, "start/" + agent, agent, 0.0, true});
  graph_.vertices[id] = start;
  dead_reckoned_[id] = start;
  graph_.fixed.push_back(id);
  Agent a;
  a.last_vertex = id;
  a.human = human;
  a.vertices.push_back(id);
  agents_[agent] = a;
}

int RfidSlamGraph::addEdge(const std::string& agent, const std::string& uid, double t, const Eigen::Vector3d& d,
                           const Eigen::Matrix3d& cov) {
  auto it = agents_.find(agent);
  if (it == agents_.end() || !d.allFinite() || !cov.allFinite()) return -1;
  Agent& a = it->second;
  Eigen::Matrix3d c = 0.5 * (cov + cov.transpose());
  // A zero-length edge (no motion since the last tag) would have zero covariance: keep it invertible.
  c += Eigen::Vector3d(1e-6, 1e-6, 1e-8).asDiagonal();
  const int id = static_cast<int>(vertices_.size());
  vertices_.push_back(RfidVertex{id, uid, agent, t, false});
  const Eigen::Vector3d guess = composePose(graph_.vertices.at(a.last_vertex), d);
  graph_.vertices[id] = guess;
  dead_reckoned_[id] = composePose(dead_reckoned_.at(a.last_vertex), d);
  PoseGraphEdge e;
  e.from = a.last_vertex;
  e.to = id;
  e.measurement = d;
  e.information = c.inverse();
  graph_.edges.push_back(e);
  a.last_vertex = id;
  a.vertices.push_back(id);

  // Loop edges: every observation of a tag to its earliest (by time, then agent), so that the graph is a function of
  // the edges alone, not of the order they arrived in (a link that held an agent's edges back delivers a tag's
  // earliest observation after later ones). A new earliest observation takes over the tag's loop edges.
  auto tag = tags_.find(uid);
  if (tag == tags_.end()) {
    tags_[uid].center = id;
  } else if (earlier(id, tag->second.center)) {
    const int old = tag->second.center;
    for (size_t k : tag->second.loops) {
      graph_.edges[k].from = id;
      graph_.edges[k].measurement.z() = loopHeading(id, graph_.edges[k].to);
    }
    tag->second.loops.push_back(addLoopEdge(id, old));
    tag->second.center = id;
  } else {
    tag->second.loops.push_back(addLoopEdge(tag->second.center, id));
  }
  return id;
}

bool RfidSlamGraph::earlier(int a, int b) const {
  const RfidVertex &va = vertices_[a], &vb = vertices_[b];
  return va.t != vb.t ? va.t < vb.t : va.agent != vb.agent ? va.agent < vb.agent : a < b;
}

size_t RfidSlamGraph::addLoopEdge(int first, int later) {
  // Eq 4.46: the two observations lie within the reader's footprint of each other, at any heading; the footprint is
  // that of the later observation's reader.
  const bool human = agents_.at(vertices_[later].agent).human;
  const double dm = human ? o_.detection_radius_human : o_.detection_radius_robot;
  const double s = o_.loop_sigma_scale * dm;
  const double st = human ? o_.loop_sigma_theta_human : o_.loop_sigma_theta_robot;
  PoseGraphEdge loop;
  loop.from = first;
  loop.to = later;
  // Zero offset. A tag has no heading: the heading difference is the dead-reckoned one (a function of the stored
  // edges and starts only, not of the solves so far, so a station restarted from its store rebuilds this graph
  // exactly), weighted so little (loop_sigma_theta) that it says next to nothing about heading.
  loop.measurement = Eigen::Vector3d(0.0, 0.0, loopHeading(first, later));
  loop.information = Eigen::Vector3d(1.0 / (s * s), 1.0 / (s * s), 1.0 / (st * st)).asDiagonal();
  loop_edge_index_.push_back(graph_.edges.size());
  graph_.edges.push_back(loop);
  ++loop_edges_;
  return graph_.edges.size() - 1;
}

double RfidSlamGraph::loopHeading(int first, int later) const {
  return wrapAngle(dead_reckoned_.at(later).z() - dead_reckoned_.at(first).z());
}

bool RfidSlamGraph::setStart(const std::string& agent, const Eigen::Vector3d& start_in_map) {
  auto it = agents_.find(agent);
  if (it == agents_.end() || !start_in_map.allFinite()) return false;
  const std::vector<int>& vs = it->second.vertices;
  const Eigen::Vector3d old = graph_.vertices.at(vs.front());
  // The rigid motion that takes the old start to the new one, applied to the agent's current estimate.
  const Eigen::Vector3d delta = composePose(start_in_map, rescue_common::inversePose(old));
  for (int v : vs) graph_.vertices[v] = composePose(delta, graph_.vertices.at(v));
  graph_.vertices[vs.front()] = start_in_map;
  dead_reckoned_[vs.front()] = start_in_map;
  for (size_t k = 1; k < vs.size(); ++k) {
    // The chain edge into vertex k (from the agent's previous vertex) carries its odometry displacement.
    for (const PoseGraphEdge& e : graph_.edges)
      if (e.to == vs[k] && e.from == vs[k - 1]) {
        dead_reckoned_[vs[k]] = composePose(dead_reckoned_.at(vs[k - 1]), e.measurement);
        break;
      }
  }
  // The dead-reckoned headings moved: so do the loop edges' (as if the agent had started there).
  for (size_t k : loop_edge_index_) {
    PoseGraphEdge& e = graph_.edges[k];
    e.measurement.z() = loopHeading(e.from, e.to);
  }
  force_full_solve_ = true;
  return true;
}

Eigen::Vector3d RfidSlamGraph::start(const std::string& agent) const {
  auto it = agents_.find(agent);
  if (it == agents_.end()) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  return graph_.vertices.at(it->second.vertices.front());
}

std::vector<int> RfidSlamGraph::agentVertices(const std::string& agent) const {
  auto it = agents_.find(agent);
  return it == agents_.end() ? std::vector<int>() : it->second.vertices;
}

PoseGraphOptimizerResult RfidSlamGraph::optimize(const PoseGraphOptimizerOptions& options) {
  PoseGraphOptimizerOptions o = options;
  o.linear_initialization = o_.linear_initialization;
  const size_t new_edges = graph_.edges.size() - edges_at_solve_;
  const bool few = optimized_ && !force_full_solve_ && o_.incremental_max_new_edges > 0 &&
                   new_edges <= static_cast<size_t>(o_.incremental_max_new_edges);
  force_full_solve_ = false;
  if (few && loop_edges_ == loops_at_solve_) {
    // Every new edge hangs a new vertex off a chain's end, placed by composition from the solved one (addEdge):
    // its residual is zero and nothing else moves, so this is the optimum of the extended graph.
    PoseGraphOptimizerResult r;
    r.initial_chi2 = r.final_chi2 = chi2(graph_);
    r.converged = true;
    r.message = "incremental: chains extended";
    edges_at_solve_ = graph_.edges.size();
    return r;
  }
  // The first loops move everything (a full solve); later, a few new edges move the solution a little.
  if (few && loops_at_solve_ > 0) o.linear_initialization = false;
  PoseGraphOptimizer opt(o);
  auto r = opt.optimize(&graph_);
  if (few && loops_at_solve_ > 0)
    r.message = "incremental (warm start): " + r.message;
  else
    full_solve_edges_ = graph_.edges.size();
  optimized_ = true;
  edges_at_solve_ = graph_.edges.size();
  loops_at_solve_ = loop_edges_;
  return r;
}

std::map<int, Eigen::Matrix3d> RfidSlamGraph::marginalCovariances() const {
  std::map<int, Eigen::Matrix3d> out;
  // Index the free vertices.
  std::map<int, int> index;
  for (const auto& v : graph_.vertices) {
    bool fixed = false;
    for (int f : graph_.fixed) fixed = fixed || f == v.first;
    if (fixed)
      out[v.first] = Eigen::Matrix3d::Zero();
    else
      index[v.first] = static_cast<int>(index.size());
  }
  const int n = static_cast<int>(index.size()) * 3;
  if (n == 0) return out;
  std::vector<Eigen::Triplet<double>> trip;
  for (const auto& e : graph_.edges) {
    Eigen::Matrix3d ji, jj;
    edgeJacobians(graph_.vertices.at(e.from), graph_.vertices.at(e.to), e.measurement, &ji, &jj);
    const Eigen::Matrix3d* j[2] = {&ji, &jj};
    const int ids[2] = {e.from, e.to};
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        auto ia = index.find(ids[a]), ib = index.find(ids[b]);
        if (ia == index.end() || ib == index.end()) continue;
        const Eigen::Matrix3d blk = j[a]->transpose() * e.information * *j[b];
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) trip.emplace_back(3 * ia->second + r, 3 * ib->second + c, blk(r, c));
      }
  }
  Eigen::SparseMatrix<double> h(n, n);
  h.setFromTriplets(trip.begin(), trip.end());
  // Factorise once, then one 3-column solve per vertex (Eigen's sparse Cholesky: a few hundred tags at most).
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(h);
  if (ldlt.info() != Eigen::Success) return out;
  for (const auto& kv : index) {
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 3);
    for (int k = 0; k < 3; ++k) rhs(3 * kv.second + k, k) = 1.0;
    const Eigen::MatrixXd x = ldlt.solve(rhs);
    out[kv.first] = x.block<3, 3>(3 * kv.second, 0);
  }
  return out;
}

}  // namespace rescue_slam
