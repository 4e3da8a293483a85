#include "rescue_slam/pose_graph.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include <Eigen/Cholesky>
#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>

#include "rescue_slam/dead_reckoning.h"

namespace rescue_slam {

namespace {

bool positiveDefinite(const Eigen::Matrix3d& m) {
  return m.isApprox(m.transpose()) && Eigen::LLT<Eigen::Matrix3d>(m).info() == Eigen::Success;
}

}  // namespace

PoseGraph2D readG2o(std::istream& in) {
  PoseGraph2D g;
  std::string line;
  int n = 0;
  auto fail = [&n](const std::string& why) { throw std::runtime_error("g2o line " + std::to_string(n) + ": " + why); };
  std::vector<std::pair<int, PoseGraphEdge>> pending;  // edges and FIX ids with their line numbers, checked at the end
  std::vector<std::pair<int, int>> fixed;
  while (std::getline(in, line)) {
    ++n;
    for (unsigned char c : line)
      if (c == 0 || (c < 0x20 && c != '\t' && c != '\r' && c != '\v' && c != '\f'))
        fail("binary data: this is not a g2o text file");
    std::istringstream s(line);
    std::string tag;
    if (!(s >> tag) || tag[0] == '#') continue;
    for (unsigned char c : tag)
      if (c < 0x21 || c > 0x7e) fail("binary data: this is not a g2o text file");
    if (tag == "VERTEX_SE2") {
      int id;
      double x, y, t;
      if (!(s >> id >> x >> y >> t)) fail("malformed VERTEX_SE2 (want: id x y theta)");
      if (!std::isfinite(x + y + t)) fail("non-finite VERTEX_SE2 " + std::to_string(id));
      if (!g.vertices.emplace(id, Eigen::Vector3d(x, y, t)).second) fail("vertex " + std::to_string(id) + " given twice");
    } else if (tag == "EDGE_SE2") {
      PoseGraphEdge e;
      double m[3], i[6];
      if (!(s >> e.from >> e.to >> m[0] >> m[1] >> m[2] >> i[0] >> i[1] >> i[2] >> i[3] >> i[4] >> i[5]))
        fail("malformed EDGE_SE2 (want: i j dx dy dtheta I11 I12 I13 I22 I23 I33)");
      e.measurement = Eigen::Vector3d(m[0], m[1], m[2]);
      e.information << i[0], i[1], i[2], i[1], i[3], i[4], i[2], i[4], i[5];
      const std::string name = "EDGE_SE2 " + std::to_string(e.from) + " " + std::to_string(e.to);
      if (!e.measurement.allFinite() || !e.information.allFinite()) fail("non-finite " + name);
      if (e.from == e.to) fail(name + " joins a vertex to itself");
      if (!positiveDefinite(e.information)) fail(name + ": the information matrix is not positive definite");
      pending.emplace_back(n, e);
    } else if (tag == "FIX") {
      int id;
      while (s >> id) fixed.emplace_back(n, id);
      if (!s.eof()) fail("malformed FIX (want: ids)");
    } else {
      fail("unsupported record " + tag.substr(0, 40) + " (read: VERTEX_SE2, EDGE_SE2, FIX)");
    }
  }
  for (const auto& p : pending) {
    n = p.first;
    if (!g.vertices.count(p.second.from) || !g.vertices.count(p.second.to)) fail("edge names an unknown vertex");
    g.edges.push_back(p.second);
  }
  for (const auto& f : fixed) {
    n = f.first;
    if (!g.vertices.count(f.second)) fail("FIX names an unknown vertex " + std::to_string(f.second));
    g.fixed.push_back(f.second);
  }
  if (g.vertices.empty()) throw std::runtime_error("no VERTEX_SE2 in " + std::to_string(n) + " lines: not a 2D g2o pose graph");
  return g;
}

std::vector<std::string> poseGraphProblems(const PoseGraph2D& g) {
  std::vector<std::string> out;
  if (g.vertices.empty()) return {"the graph has no vertices"};
  for (int f : g.fixed)
    if (!g.vertices.count(f)) out.push_back("fixed vertex " + std::to_string(f) + " does not exist");
  std::unordered_map<int, std::vector<int>> adjacent;
  for (size_t k = 0; k < g.edges.size(); ++k) {
    const PoseGraphEdge& e = g.edges[k];
    if (!g.vertices.count(e.from) || !g.vertices.count(e.to)) {
      out.push_back("edge " + std::to_string(k) + " names an unknown vertex");
      continue;
    }
    if (!e.measurement.allFinite() || !positiveDefinite(e.information)) {
      out.push_back("edge " + std::to_string(e.from) + " -> " + std::to_string(e.to) +
                    ": the information matrix is not positive definite or the measurement is not finite");
      continue;
    }
    adjacent[e.from].push_back(e.to);
    adjacent[e.to].push_back(e.from);
  }
  // Every vertex must be tied to the gauge by edges: a part without one floats (its system is singular).
  std::vector<int> queue;
  for (int f : g.fixed)
    if (g.vertices.count(f)) queue.push_back(f);
  if (queue.empty()) queue.push_back(g.vertices.begin()->first);
  std::unordered_map<int, bool> seen;
  for (int q : queue) seen[q] = true;
  for (size_t q = 0; q < queue.size(); ++q)
    for (int v : adjacent[queue[q]])
      if (!seen[v]) {
        seen[v] = true;
        queue.push_back(v);
      }
  std::vector<int> floating;
  for (const auto& v : g.vertices)
    if (!seen[v.first]) floating.push_back(v.first);
  if (!floating.empty()) {
    std::string list;
    for (size_t k = 0; k < floating.size() && k < 5; ++k) list += (k ? ", " : "") + std::to_string(floating[k]);
    if (floating.size() > 5) list += ", ...";
    out.push_back(std::to_string(floating.size()) + " vertices (" + list + ") are not connected by edges to " +
                  (g.fixed.empty() ? "vertex " + std::to_string(g.vertices.begin()->first) + " (the gauge)" : "a fixed vertex") +
                  ": their poses are undetermined");
  }
  return out;
}

PoseGraph2D readG2oFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open " + path);
  try {
    return readG2o(f);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

void writeG2o(const PoseGraph2D& g, std::ostream& out) {
  out << std::setprecision(17);
  for (const auto& v : g.vertices) out << "VERTEX_SE2 " << v.first << ' ' << v.second.x() << ' ' << v.second.y() << ' ' << v.second.z() << '\n';
  for (int id : g.fixed) out << "FIX " << id << '\n';
  for (const auto& e : g.edges) {
    const Eigen::Matrix3d& I = e.information;
    out << "EDGE_SE2 " << e.from << ' ' << e.to << ' ' << e.measurement.x() << ' ' << e.measurement.y() << ' '
        << e.measurement.z() << ' ' << I(0, 0) << ' ' << I(0, 1) << ' ' << I(0, 2) << ' ' << I(1, 1) << ' ' << I(1, 2)
        << ' ' << I(2, 2) << '\n';
  }
}

Eigen::Vector3d edgeError(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, const Eigen::Vector3d& z) {
  const double ci = std::cos(xi.z()), si = std::sin(xi.z()), cz = std::cos(z.z()), sz = std::sin(z.z());
  const double dx = xj.x() - xi.x(), dy = xj.y() - xi.y();
  // Xi^-1 Xj translation, then Z^-1 applied: Rz^T (Ri^T (tj - ti) - tz).
  const double lx = ci * dx + si * dy - z.x(), ly = -si * dx + ci * dy - z.y();
  return Eigen::Vector3d(cz * lx + sz * ly, -sz * lx + cz * ly, wrapAngle(xj.z() - xi.z() - z.z()));
}

void edgeJacobians(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, const Eigen::Vector3d& z, Eigen::Matrix3d* ji,
                   Eigen::Matrix3d* jj) {
  const double ci = std::cos(xi.z()), si = std::sin(xi.z()), cz = std::cos(z.z()), sz = std::sin(z.z());
  const double dx = xj.x() - xi.x(), dy = xj.y() - xi.y();
  Eigen::Matrix2d rz_t, ri_t, dri_t;
  rz_t << cz, sz, -sz, cz;
  ri_t << ci, si, -si, ci;
  dri_t << -si, ci, -ci, -si;  // d Ri^T / d theta_i
  const Eigen::Matrix2d a = rz_t * ri_t;
  const Eigen::Vector2d dth = rz_t * dri_t * Eigen::Vector2d(dx, dy);
  ji->setZero();
  jj->setZero();
  ji->topLeftCorner<2, 2>() = -a;
  ji->block<2, 1>(0, 2) = dth;
  (*ji)(2, 2) = -1.0;
  jj->topLeftCorner<2, 2>() = a;
  (*jj)(2, 2) = 1.0;
}

double chi2(const PoseGraph2D& g) {
  double sum = 0.0;
  for (const auto& e : g.edges) {
    const Eigen::Vector3d r = edgeError(g.vertices.at(e.from), g.vertices.at(e.to), e.measurement);
    sum += r.dot(e.information * r);
  }
  return sum;
}

namespace {

// Both back ends keep their symbolic analysis (ordering, elimination tree, supernodes) while the pattern stays.
template <typename Factorisation>
class CachedSolver : public SparseSpdSolver {
 public:
  explicit CachedSolver(const char* name) : name_(name) {}
  std::string name() const override { return name_; }
  bool solve(const Eigen::SparseMatrix<double>& h, const Eigen::VectorXd& b, Eigen::VectorXd* x) override {
    if (!analysed_ || h.nonZeros() != nnz_ || h.rows() != rows_) {
      f_.analyzePattern(h);
      analysed_ = true;
      nnz_ = h.nonZeros();
      rows_ = h.rows();
    }
    f_.factorize(h);
    if (f_.info() != Eigen::Success || !positiveDefinite()) return false;
    *x = f_.solve(b);
    return f_.info() == Eigen::Success && x->allFinite();
  }

 private:
  bool positiveDefinite() const;
  const char* name_;
  Factorisation f_;
  bool analysed_ = false;
  Eigen::Index nnz_ = 0, rows_ = 0;
};

using CholmodLlt = Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>;
using CholmodSimplicial = Eigen::CholmodSimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower>;
// CHOLMOD's own choice: supernodal where the factor is dense enough to pay (flops / nnz(L) >= 40), else simplicial.
struct CholmodAuto : Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> {
  CholmodAuto() { setMode(Eigen::CholmodAuto); }
};
using EigenLdlt = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower>;
// CHOLMOD's LL^T reports a non-positive-definite matrix through info(); an LDL^T needs its D checked.
template <> bool CachedSolver<CholmodLlt>::positiveDefinite() const { return true; }
template <> bool CachedSolver<CholmodSimplicial>::positiveDefinite() const { return true; }
template <> bool CachedSolver<CholmodAuto>::positiveDefinite() const { return true; }
template <> bool CachedSolver<EigenLdlt>::positiveDefinite() const { return (f_.vectorD().array() > 0.0).all(); }

}  // namespace

std::unique_ptr<SparseSpdSolver> makeCholmodSolver() {
  return std::unique_ptr<SparseSpdSolver>(new CachedSolver<CholmodLlt>("CHOLMOD supernodal LLt"));
}
std::unique_ptr<SparseSpdSolver> makeCholmodAutoSolver() {
  return std::unique_ptr<SparseSpdSolver>(new CachedSolver<CholmodAuto>("CHOLMOD (auto: simplicial or supernodal)"));
}
std::unique_ptr<SparseSpdSolver> makeCholmodSimplicialSolver() {
  return std::unique_ptr<SparseSpdSolver>(new CachedSolver<CholmodSimplicial>("CHOLMOD simplicial LLt"));
}
std::unique_ptr<SparseSpdSolver> makeEigenLdltSolver() {
  return std::unique_ptr<SparseSpdSolver>(new CachedSolver<EigenLdlt>("Eigen simplicial LDLt"));
}

bool linearInitialization(PoseGraph2D* graph) {
  PoseGraph2D& g = *graph;
  if (g.vertices.size() < 2) return false;
  std::vector<int> fixed = g.fixed;
  if (fixed.empty()) fixed.push_back(g.vertices.begin()->first);
  std::unordered_map<int, int> index;
  int n = 0;
  for (const auto& v : g.vertices)
    if (std::find(fixed.begin(), fixed.end(), v.first) == fixed.end()) index[v.first] = n++;
  auto idx = [&](int id) { auto it = index.find(id); return it == index.end() ? -1 : it->second; };
  // 1. Orientations. The wrap of each edge is read off orientations composed along a breadth-first spanning tree of
  // the measurements (as LAGO does), which is consistent by construction whatever the initial guess is.
  std::map<int, double> tree;
  {
    std::map<int, std::vector<std::pair<int, double>>> adj;  // neighbour, theta_neighbour - theta_self
    for (const auto& e : g.edges) {
      adj[e.from].emplace_back(e.to, e.measurement.z());
      adj[e.to].emplace_back(e.from, -e.measurement.z());
    }
    std::vector<int> queue;
    for (int f : fixed) { tree[f] = g.vertices.at(f).z(); queue.push_back(f); }
    for (size_t q = 0; q < queue.size(); ++q)
      for (const auto& nb : adj[queue[q]])
        if (!tree.count(nb.first)) { tree[nb.first] = tree[queue[q]] + nb.second; queue.push_back(nb.first); }
    for (const auto& v : g.vertices)
      if (!tree.count(v.first)) tree[v.first] = v.second.z();  // not connected to the gauge: keep the guess
  }
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  for (const auto& e : g.edges) {
    const int i = idx(e.from), j = idx(e.to);
    const double ti = g.vertices.at(e.from).z(), tj = g.vertices.at(e.to).z();
    const double k = std::round((tree[e.to] - tree[e.from] - e.measurement.z()) / (2.0 * M_PI));
    const double d = e.measurement.z() + 2.0 * M_PI * k;  // theta_j - theta_i = d
    const double w = std::max(e.information(2, 2), 1e-12);
    if (i >= 0) { t.emplace_back(i, i, w); b[i] -= w * d; }
    if (j >= 0) { t.emplace_back(j, j, w); b[j] += w * d; }
    if (i >= 0 && j >= 0) { t.emplace_back(std::max(i, j), std::min(i, j), -w); }
    if (i < 0 && j >= 0) b[j] += w * ti;
    if (j < 0 && i >= 0) b[i] += w * tj;
  }
  Eigen::SparseMatrix<double> h(n, n);
  h.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd theta;
  auto solver = makeCholmodAutoSolver();
  if (!solver->solve(h, b, &theta)) return false;
  std::map<int, double> angle;
  for (const auto& v : g.vertices) angle[v.first] = idx(v.first) < 0 ? v.second.z() : theta[idx(v.first)];
  // 2. Positions, with the orientations fixed: t_j - t_i = R(theta_i) z_t, weighted by the rotated translational
  // information.
  t.clear();
  Eigen::VectorXd bp = Eigen::VectorXd::Zero(2 * n);
  for (const auto& e : g.edges) {
    const int i = idx(e.from), j = idx(e.to);
    const double c = std::cos(angle[e.from]), s = std::sin(angle[e.from]);
    Eigen::Matrix2d r;
    r << c, -s, s, c;
    const Eigen::Vector2d d = r * e.measurement.head<2>();
    const Eigen::Matrix2d w = r * e.information.topLeftCorner<2, 2>() * r.transpose();
    auto add = [&](int row, int col, const Eigen::Matrix2d& blk) {
      for (int a = 0; a < 2; ++a)
        for (int cc = 0; cc < 2; ++cc)
          if (2 * row + a >= 2 * col + cc) t.emplace_back(2 * row + a, 2 * col + cc, blk(a, cc));
    };
    if (i >= 0) { add(i, i, w); bp.segment<2>(2 * i) -= w * d; }
    if (j >= 0) { add(j, j, w); bp.segment<2>(2 * j) += w * d; }
    if (i >= 0 && j >= 0) {
      if (j > i) add(j, i, -w);
      else add(i, j, -w);
    }
    if (i < 0 && j >= 0) bp.segment<2>(2 * j) += w * g.vertices.at(e.from).head<2>();
    if (j < 0 && i >= 0) bp.segment<2>(2 * i) += w * g.vertices.at(e.to).head<2>();
  }
  Eigen::SparseMatrix<double> hp(2 * n, 2 * n);
  hp.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd pos;
  auto solver2 = makeCholmodAutoSolver();
  if (!solver2->solve(hp, bp, &pos)) return false;
  for (auto& v : g.vertices) {
    const int i = idx(v.first);
    if (i < 0) continue;
    v.second = Eigen::Vector3d(pos[2 * i], pos[2 * i + 1], wrapAngle(angle[v.first]));
  }
  return true;
}

PoseGraphOptimizer::PoseGraphOptimizer(const PoseGraphOptimizerOptions& options, std::unique_ptr<SparseSpdSolver> solver)
    : options_(options), solver_(std::move(solver)) {}

PoseGraphOptimizerResult PoseGraphOptimizer::optimize(PoseGraph2D* graph) {
  PoseGraphOptimizerResult res;
  PoseGraph2D& g = *graph;
  const std::vector<std::string> problems = poseGraphProblems(g);
  if (!problems.empty()) {
    for (const auto& p : problems) res.error += (res.error.empty() ? "" : "; ") + p;
    res.message = "not optimised";
    return res;
  }
  // Index the free vertices; fixed ones (the gauge) are left out of the system.
  std::vector<int> fixed = g.fixed;
  if (fixed.empty()) fixed.push_back(g.vertices.begin()->first);
  std::unordered_map<int, int> index;
  std::vector<Eigen::Vector3d*> state;
  for (auto& v : g.vertices) {
    if (std::find(fixed.begin(), fixed.end(), v.first) != fixed.end()) continue;
    index[v.first] = static_cast<int>(state.size());
    state.push_back(&v.second);
  }
  const int n = static_cast<int>(state.size()) * 3;
  struct EdgeRef { const PoseGraphEdge* e; Eigen::Vector3d* xi; Eigen::Vector3d* xj; int bi; int bj; };
  std::vector<EdgeRef> edges;
  edges.reserve(g.edges.size());
  for (const auto& e : g.edges) {
    auto fi = index.find(e.from), fj = index.find(e.to);
    edges.push_back({&e, &g.vertices.at(e.from), &g.vertices.at(e.to), fi == index.end() ? -1 : fi->second * 3,
                     fj == index.end() ? -1 : fj->second * 3});
  }
  auto total_chi2 = [&]() {
    double s = 0.0;
    for (const EdgeRef& r : edges) {
      const Eigen::Vector3d err = edgeError(*r.xi, *r.xj, r.e->measurement);
      s += err.dot(r.e->information * err);
    }
    return s;
  };

  // The sparsity pattern is fixed: build the triplet positions once and refill the values each iteration.
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(edges.size() * 27 + n);
  Eigen::SparseMatrix<double> h(n, n);
  Eigen::VectorXd b(n), dx(n), diag(n);
  Eigen::SparseMatrix<double> damped;
  auto linearise = [&]() {
    triplets.clear();
    b.setZero();
    for (const EdgeRef& r : edges) {
      Eigen::Matrix3d ji, jj;
      edgeJacobians(*r.xi, *r.xj, r.e->measurement, &ji, &jj);
      if (options_.local_parametrisation) {
        // x (+) d = (t + R(theta) d_t, theta + d_theta), as g2o's SE2 vertex: d e / d d = d e / d x * diag(R, 1).
        auto local = [](const Eigen::Vector3d& x, Eigen::Matrix3d* j) {
          const double c = std::cos(x.z()), s = std::sin(x.z());
          Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
          m.topLeftCorner<2, 2>() << c, -s, s, c;
          *j = *j * m;
        };
        local(*r.xi, &ji);
        local(*r.xj, &jj);
      }
      const Eigen::Vector3d err = edgeError(*r.xi, *r.xj, r.e->measurement);
      const Eigen::Matrix3d& om = r.e->information;
      const Eigen::Matrix3d oji = om * ji, ojj = om * jj;
      auto add = [&](int row, int col, const Eigen::Matrix3d& blk) {
        for (int a = 0; a < 3; ++a)
          for (int c = 0; c < 3; ++c)
            if (row + a >= col + c) triplets.emplace_back(row + a, col + c, blk(a, c));  // lower triangle
      };
      if (r.bi >= 0) {
        add(r.bi, r.bi, ji.transpose() * oji);
        b.segment<3>(r.bi) -= ji.transpose() * om * err;
      }
      if (r.bj >= 0) {
        add(r.bj, r.bj, jj.transpose() * ojj);
        b.segment<3>(r.bj) -= jj.transpose() * om * err;
      }
      if (r.bi >= 0 && r.bj >= 0) {
        if (r.bj > r.bi) add(r.bj, r.bi, jj.transpose() * oji);
        else add(r.bi, r.bj, ji.transpose() * ojj);
      }
    }
    for (int k = 0; k < n; ++k) triplets.emplace_back(k, k, 0.0);  // keep the diagonal in the pattern
    h.setFromTriplets(triplets.begin(), triplets.end());
    diag = h.diagonal();
  };

  res.initial_chi2 = total_chi2();
  // The linear start is used even where its chi2 is higher than the guess's: its orientations are consistent with
  // the measurements, which is what keeps the iteration out of the local minima of a poor guess (MITb, INTEL).
  if (options_.linear_initialization && !linearInitialization(&g)) res.message = "linear initialisation singular; ";
  double current = total_chi2();
  const bool lm = options_.method == PoseGraphOptimizerOptions::LEVENBERG_MARQUARDT;
  double lambda = -1.0, nu = 2.0;
  int rejected = 0;
  std::vector<Eigen::Vector3d> backup(state.size());
  linearise();
  const bool marquardt = options_.damping == PoseGraphOptimizerOptions::MARQUARDT;
  const double lambda_scale = marquardt ? 1.0 : diag.maxCoeff();
  if (lm) lambda = options_.initial_lambda * lambda_scale;
  auto damping = [&](int k) { return marquardt ? std::max(diag[k], 1e-9) : 1.0; };
  while (res.iterations < options_.max_iterations) {
    damped = h;
    if (lm && lambda > 0.0)
      for (int k = 0; k < n; ++k) damped.coeffRef(k, k) += lambda * damping(k);
    ++res.iterations;
    const bool ok = solver_->solve(damped, b, &dx);
    if (!ok) {
      if (!lm) { res.error = "the normal equations are not positive definite"; break; }
      if (lambda == 0.0) lambda = options_.damping_on_rejection * lambda_scale;
      lambda *= nu;
      nu *= 2.0;
      if (++rejected > options_.max_rejected_steps) { res.error = "the normal equations stayed singular under damping"; break; }
      continue;
    }
    for (size_t k = 0; k < state.size(); ++k) {
      backup[k] = *state[k];
      Eigen::Vector3d d = dx.segment<3>(3 * k);
      if (options_.local_parametrisation) {
        const double c = std::cos(state[k]->z()), s = std::sin(state[k]->z());
        d.head<2>() = Eigen::Vector2d(c * d.x() - s * d.y(), s * d.x() + c * d.y());
      }
      *state[k] += d;
      (*state[k]).z() = wrapAngle((*state[k]).z());
    }
    const double next = total_chi2();
    if (!lm) {
      const double gain = current - next;
      current = next;
      ++res.accepted_steps;
      if (std::abs(gain) <= options_.relative_chi2_tolerance * current) { res.converged = true; break; }
      linearise();
      continue;
    }
    // Gain ratio: actual reduction over the reduction the damped quadratic model predicts.
    Eigen::VectorXd hdx = dx;
    for (int k = 0; k < n; ++k) hdx[k] = lambda * damping(k) * dx[k];
    const double predicted = dx.dot(hdx + b);
    const double rho = predicted > 0 ? (current - next) / predicted : -1.0;
    if (next < current && rho > 0) {
      const double improvement = (current - next) / std::max(current, 1e-300);
      current = next;
      ++res.accepted_steps;
      rejected = 0;
      lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      if (lambda < 1e-3 * options_.damping_on_rejection * lambda_scale) lambda = 0.0;  // back to Gauss-Newton
      nu = 2.0;
      if (improvement <= options_.relative_chi2_tolerance) { res.converged = true; break; }
      linearise();
    } else {
      for (size_t k = 0; k < state.size(); ++k) *state[k] = backup[k];
      if (lambda == 0.0) lambda = options_.damping_on_rejection * lambda_scale;
      lambda *= nu;
      nu *= 2.0;
      if (++rejected > options_.max_rejected_steps) { res.converged = true; res.message += "no further decrease; "; break; }
    }
  }
  res.final_chi2 = current;
  res.message += res.converged ? "converged" : "iteration limit";
  return res;
}

}  // namespace rescue_slam
