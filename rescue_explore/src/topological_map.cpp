#include "rescue_explore/topological_map.h"

#include <cmath>
#include <queue>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace rescue_explore {

void TopologicalMap::addVertex(const std::string& id, VertexKind kind) {
  if (id.empty()) throw std::invalid_argument("TopologicalMap: an empty vertex id");
  kinds_[id] = kind;
}

bool TopologicalMap::addMeasurement(const std::string& key, const EdgeMeasurement& m) {
  if (m.from.empty() || m.to.empty()) throw std::invalid_argument("TopologicalMap: a measurement without both ends");
  if (m.from == m.to) throw std::invalid_argument("TopologicalMap: a self-edge at " + m.from);
  if (!m.displacement.allFinite() || !m.covariance.allFinite())
    throw std::invalid_argument("TopologicalMap: a non-finite measurement " + m.from + " -> " + m.to);
  if ((m.covariance - m.covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + m.covariance.norm()) ||
      Eigen::LLT<Eigen::Matrix2d>(m.covariance).info() != Eigen::Success)
    throw std::invalid_argument("TopologicalMap: the covariance of " + m.from + " -> " + m.to +
                                " is not symmetric positive definite");
  if (measurements_.count(key)) return false;
  if (!kinds_.count(m.from)) kinds_[m.from] = VertexKind::TAG;
  if (!kinds_.count(m.to)) kinds_[m.to] = VertexKind::TAG;
  measurements_.emplace(key, m);
  return true;
}

int TopologicalMap::merge(const TopologicalMap& other) {
  for (const auto& [id, kind] : other.kinds_)
    if (!kinds_.count(id) || kind != VertexKind::TAG) kinds_[id] = kind;  // a start or victim kind wins over "tag"
  int added = 0;
  for (const auto& [key, m] : other.measurements_) added += measurements_.emplace(key, m).second ? 1 : 0;
  return added;
}

void TopologicalMap::removeVertex(const std::string& id) {
  kinds_.erase(id);
  for (auto it = measurements_.begin(); it != measurements_.end();)
    it = (it->second.from == id || it->second.to == id) ? measurements_.erase(it) : std::next(it);
}

std::vector<MergedEdge> TopologicalMap::edges() const {
  struct Sum {
    Eigen::Matrix2d information = Eigen::Matrix2d::Zero();
    Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
    int n = 0;
  };
  std::map<std::pair<std::string, std::string>, Sum> sums;
  for (const auto& [key, m] : measurements_) {
    const bool forward = m.from < m.to;
    auto& s = sums[forward ? std::make_pair(m.from, m.to) : std::make_pair(m.to, m.from)];
    const Eigen::Matrix2d info = m.covariance.inverse();
    s.information += info;
    s.weighted += info * (forward ? m.displacement : Eigen::Vector2d(-m.displacement));
    ++s.n;
  }
  std::vector<MergedEdge> out;
  for (const auto& [ends, s] : sums) {
    MergedEdge e;
    e.from = ends.first;
    e.to = ends.second;
    e.covariance = s.information.inverse();
    e.displacement = e.covariance * s.weighted;
    e.measurements = s.n;
    out.push_back(e);
  }
  return out;
}

WeightedGraph TopologicalMap::graph() const {
  WeightedGraph g;
  for (const auto& [id, kind] : kinds_) g.addVertex(id);
  for (const auto& e : edges()) g.setEdge(g.index(e.from), g.index(e.to), e.displacement.norm());
  return g;
}

std::map<std::string, Eigen::Vector2d> TopologicalMap::positions(const std::string& root,
                                                                 const Eigen::Vector2d& root_position) const {
  std::map<std::string, Eigen::Vector2d> out;
  if (!kinds_.count(root)) return out;
  std::map<std::string, std::vector<std::pair<std::string, Eigen::Vector2d>>> adjacent;
  for (const auto& e : edges()) {
    adjacent[e.from].push_back({e.to, e.displacement});
    adjacent[e.to].push_back({e.from, -e.displacement});
  }
  // Along the shortest paths (by |D|), so that a position accumulates as few displacements as possible.
  using Item = std::pair<double, std::string>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  std::map<std::string, double> dist;
  out[root] = root_position;
  dist[root] = 0.0;
  open.push({0.0, root});
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (d > dist[v]) continue;
    for (const auto& [w, disp] : adjacent[v]) {
      const double nd = d + disp.norm();
      const auto it = dist.find(w);
      if (it == dist.end() || nd < it->second) {
        dist[w] = nd;
        out[w] = out[v] + disp;
        open.push({nd, w});
      }
    }
  }
  return out;
}

std::vector<std::string> TopologicalMap::shortestPath(const std::string& from, const std::string& to) const {
  const WeightedGraph g = graph();
  const int a = g.index(from), b = g.index(to);
  std::vector<std::string> out;
  if (a < 0 || b < 0) return out;
  for (int v : g.dijkstra(b).pathToSource(a)) out.push_back(g.id(v));
  return out;
}

RobotTopoMap::RobotTopoMap(const std::string& agent, const RobotTopoMapOptions& options)
    : agent_(agent), start_id_("start/" + agent), o_(options) {
  if (agent.empty()) throw std::invalid_argument("RobotTopoMap: the agent needs a name");
  if (!(o_.sigma_base > 0.0) || !(o_.sigma_per_sqrt_m >= 0.0))
    throw std::invalid_argument("RobotTopoMap: sigma_base must be positive and sigma_per_sqrt_m >= 0");
}

Eigen::Vector2d RobotTopoMap::toNorth(const Eigen::Vector2d& v) const {
  const double c = std::cos(o_.odom_heading), s = std::sin(o_.odom_heading);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

Eigen::Vector2d RobotTopoMap::fromNorth(const Eigen::Vector2d& v) const {
  const double c = std::cos(o_.odom_heading), s = std::sin(o_.odom_heading);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y()};
}

void RobotTopoMap::setStart(const Eigen::Vector2d& odom_xy) {
  if (start_ || !odom_xy.allFinite()) return;
  start_ = odom_xy;
  map_.addVertex(start_id_, VertexKind::START);
  if (at_.empty()) at_xy_ = odom_xy;
}

void RobotTopoMap::addTeammateStart(const std::string& mate, const Eigen::Vector2d& north_offset) {
  if (mate.empty() || mate == agent_ || !north_offset.allFinite()) return;
  const std::string other = "start/" + mate;
  map_.addVertex(start_id_, VertexKind::START);
  map_.addVertex(other, VertexKind::START);
  EdgeMeasurement m;
  const bool mine_first = start_id_ < other;
  m.from = mine_first ? start_id_ : other;
  m.to = mine_first ? other : start_id_;
  m.displacement = mine_first ? north_offset : Eigen::Vector2d(-north_offset);
  m.covariance = 0.01 * Eigen::Matrix2d::Identity();  // surveyed entry points: 0.1 m
  // "<source>/<serial>" like every other key (the RfidGraph message carries them as agent and counter).
  map_.addMeasurement("team:" + m.from + ":" + m.to + "/0", m);
}

bool RobotTopoMap::read(const std::string& uid, const Eigen::Vector2d& odom_xy) {
  if (uid.empty() || !odom_xy.allFinite() || uid == at_) return false;
  std::string from = at_;
  Eigen::Vector2d from_xy = at_xy_;
  if (from.empty() && start_) from = start_id_, from_xy = *start_;
  if (!own_.count(uid)) own_[uid] = odom_xy;
  map_.addVertex(uid, VertexKind::TAG);
  if (!from.empty()) {
    EdgeMeasurement m;
    m.from = from;
    m.to = uid;
    const Eigen::Vector2d d = odom_xy - from_xy;
    m.displacement = toNorth(d);
    const double var = o_.sigma_base * o_.sigma_base + o_.sigma_per_sqrt_m * o_.sigma_per_sqrt_m * d.norm();
    m.covariance = var * Eigen::Matrix2d::Identity();
    map_.addMeasurement(agent_ + "/" + std::to_string(serial_++), m);
  }
  at_ = uid;
  at_xy_ = odom_xy;
  return true;
}

std::map<std::string, Eigen::Vector2d> RobotTopoMap::positions() const {
  std::map<std::string, Eigen::Vector2d> out;
  std::string root;
  Eigen::Vector2d root_xy = Eigen::Vector2d::Zero();
  if (start_) {
    root = start_id_, root_xy = *start_;
  } else if (!own_.empty()) {
    root = own_.begin()->first, root_xy = own_.begin()->second;
  } else {
    return out;
  }
  for (const auto& [id, north] : map_.positions(root, Eigen::Vector2d::Zero())) out[id] = root_xy + fromNorth(north);
  for (const auto& [id, xy] : own_) out[id] = xy;  // where this robot read them
  if (start_) out[start_id_] = *start_;
  return out;
}

std::optional<Eigen::Vector2d> RobotTopoMap::placeTeammate(const std::string& uid,
                                                           const Eigen::Vector2d& north_displacement) const {
  if (!north_displacement.allFinite()) return std::nullopt;
  const auto p = positions();
  const auto it = p.find(uid);
  if (it == p.end()) return std::nullopt;
  return it->second + fromNorth(north_displacement);
}

}  // namespace rescue_explore
