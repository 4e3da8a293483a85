#include "rescue_slam/pose_graph.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include <Eigen/LU>
#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <amd.h>

#include "rescue_slam/dead_reckoning.h"

namespace rescue_slam {

namespace {

// Symmetric with positive leading minors (Sylvester's criterion; a 3x3 needs no factorisation).
bool positiveDefinite(const Eigen::Matrix3d& m) {
  if (!m.isApprox(m.transpose())) return false;
  const double m2 = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
  return m(0, 0) > 0.0 && m2 > 0.0 && m.determinant() > 0.0;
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
      if (!g.vertices.emplace(id, Eigen::Vector3d(x, y, t)).second)
        fail("vertex " + std::to_string(id) + " given twice");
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
  if (g.vertices.empty())
    throw std::runtime_error("no VERTEX_SE2 in " + std::to_string(n) + " lines: not a 2D g2o pose graph");
  return g;
}

std::vector<std::string> poseGraphProblems(const PoseGraph2D& g) {
  std::vector<std::string> out;
  if (g.vertices.empty()) return {"the graph has no vertices"};
  std::unordered_map<int, int> dense;  // vertex id -> its place in the ordered map
  dense.reserve(2 * g.vertices.size());
  std::vector<int> id;
  id.reserve(g.vertices.size());
  for (const auto& v : g.vertices) {
    dense[v.first] = static_cast<int>(id.size());
    id.push_back(v.first);
  }
  const int nv = static_cast<int>(id.size());
  for (int f : g.fixed)
    if (!dense.count(f)) out.push_back("fixed vertex " + std::to_string(f) + " does not exist");
  // Union-find over the usable edges: every vertex must be tied to the gauge (a part without one floats: its
  // system is singular).
  std::vector<int> parent(nv);
  for (int k = 0; k < nv; ++k) parent[k] = k;
  auto root = [&](int k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  for (size_t k = 0; k < g.edges.size(); ++k) {
    const PoseGraphEdge& e = g.edges[k];
    auto a = dense.find(e.from), b = dense.find(e.to);
    if (a == dense.end() || b == dense.end()) {
      out.push_back("edge " + std::to_string(k) + " names an unknown vertex");
      continue;
    }
    if (!e.measurement.allFinite() || !positiveDefinite(e.information)) {
      out.push_back("edge " + std::to_string(e.from) + " -> " + std::to_string(e.to) +
                    ": the information matrix is not positive definite or the measurement is not finite");
      continue;
    }
    parent[root(a->second)] = root(b->second);
  }
  std::vector<char> anchored(nv, 0);
  bool any_fixed = false;
  for (int f : g.fixed) {
    auto it = dense.find(f);
    if (it != dense.end()) anchored[root(it->second)] = 1, any_fixed = true;
  }
  if (!any_fixed) anchored[root(0)] = 1;
  std::vector<int> floating;
  for (int k = 0; k < nv; ++k)
    if (!anchored[root(k)]) floating.push_back(id[k]);
  if (!floating.empty()) {
    std::string list;
    for (size_t k = 0; k < floating.size() && k < 5; ++k) list += (k ? ", " : "") + std::to_string(floating[k]);
    if (floating.size() > 5) list += ", ...";
    out.push_back(std::to_string(floating.size()) + " vertices (" + list + ") are not connected by edges to " +
                  (g.fixed.empty() ? "vertex " + std::to_string(id[0]) + " (the gauge)" : "a fixed vertex") +
                  ": their poses are undetermined");
  }
  return out;
}

PoseGraph2D readG2oFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open " + path);
  try {
    return readG2o(f);
  } catch (const std::runtime_error& e) { throw std::runtime_error(path + ": " + e.what()); }
}

void writeG2o(const PoseGraph2D& g, std::ostream& out) {
  out << std::setprecision(17);
  for (const auto& v : g.vertices)
    out << "VERTEX_SE2 " << v.first << ' ' << v.second.x() << ' ' << v.second.y() << ' ' << v.second.z() << '\n';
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

double robustCost(double chi2, double huber_width) {
  if (huber_width <= 0.0 || chi2 <= huber_width * huber_width) return chi2;
  return 2.0 * huber_width * std::sqrt(chi2) - huber_width * huber_width;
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
  void setPreordered(bool preordered) override {
    if (preordered != preordered_) analysed_ = false;
    preordered_ = preordered;
  }
  bool solve(const Eigen::SparseMatrix<double>& h, const Eigen::VectorXd& b, Eigen::VectorXd* x) override {
    if (!analysed_ || h.nonZeros() != nnz_ || h.rows() != rows_) {
      configureOrdering(preordered_);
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
  void configureOrdering(bool preordered);
  const char* name_;
  Factorisation f_;
  bool preordered_ = false;
  bool analysed_ = false;
  Eigen::Index nnz_ = 0, rows_ = 0;
};

// Eigen's CHOLMOD wrappers report success whatever CHOLMOD found (it only warns "not positive definite" and leaves
// a partial factor): the factor itself says whether the matrix was, by its `minor` (the column where it stopped)
// and, for LDL^T, which CHOLMOD computes for indefinite matrices too, the signs of D.
template <typename Base>
struct CheckedCholmod : Base {
  bool complete() const {
    const cholmod_factor* l = this->m_cholmodFactor;
    if (!l || l->minor < l->n) return false;
    if (l->is_ll || l->is_super) return true;
    const auto* p = static_cast<const int*>(l->p);
    const auto* x = static_cast<const double*>(l->x);
    for (size_t j = 0; j < l->n; ++j)
      if (!(x[p[j]] > 0.0)) return false;  // D(j, j) is the first entry of column j
    return true;
  }
};
using CholmodLlt = CheckedCholmod<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Upper>>;
using CholmodSimplicial = CheckedCholmod<Eigen::CholmodSimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Upper>>;
// CHOLMOD's own choice: supernodal where the factor is dense enough to pay (flops / nnz(L) >= 40), else simplicial.
struct CholmodAuto : CheckedCholmod<Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Upper>> {
  CholmodAuto() { setMode(Eigen::CholmodAuto); }
};
// Simplicial LDL^T: no square roots, and on these very sparse 2D graphs the fastest (killian 0.0157 vs 0.0167 s
// for LL^T in-process).
struct CholmodLdlt : CheckedCholmod<Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Upper>> {
  CholmodLdlt() { setMode(Eigen::CholmodLDLt); }
};
using EigenLdlt = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper>;
template <>
bool CachedSolver<CholmodLlt>::positiveDefinite() const {
  return f_.complete();
}
template <>
bool CachedSolver<CholmodSimplicial>::positiveDefinite() const {
  return f_.complete();
}
template <>
bool CachedSolver<CholmodAuto>::positiveDefinite() const {
  return f_.complete();
}
template <>
bool CachedSolver<CholmodLdlt>::positiveDefinite() const {
  return f_.complete();
}
template <>
bool CachedSolver<EigenLdlt>::positiveDefinite() const {
  return (f_.vectorD().array() > 0.0).all();
}
// A preordered matrix goes to CHOLMOD as it is: no ordering of its own and no postordering, so that its factor's
// permutation is the identity and a factorisation need not permute (transpose) the matrix first.
template <typename F>
void cholmodOrdering(F& f, bool preordered) {
  cholmod_common& c = f.cholmod();
  c.print = 0;  // a matrix that is not positive definite is reported by solve() returning false, not on stderr
  if (preordered) {
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_NATURAL;
    c.postorder = 0;
  } else {
    c.nmethods = 0;  // CHOLMOD's default: AMD (METIS only where AMD's fill is poor)
    c.method[0].ordering = CHOLMOD_GIVEN;
    c.postorder = 1;
  }
}
template <>
void CachedSolver<CholmodLlt>::configureOrdering(bool p) {
  cholmodOrdering(f_, p);
}
template <>
void CachedSolver<CholmodSimplicial>::configureOrdering(bool p) {
  cholmodOrdering(f_, p);
}
template <>
void CachedSolver<CholmodAuto>::configureOrdering(bool p) {
  cholmodOrdering(f_, p);
}
template <>
void CachedSolver<CholmodLdlt>::configureOrdering(bool p) {
  cholmodOrdering(f_, p);
}
template <>
void CachedSolver<EigenLdlt>::configureOrdering(bool) {}  // its AMD ordering is a template argument

// A fill-reducing order of a pose graph's vertices: AMD (SuiteSparse) on the graph of its free vertices, whose
// blocks are its normal equations' pattern, so that systems of 1, 2 or 3 unknowns per vertex share it and the
// ordering works on a ninth of the 3-unknown matrix. Returns the new position of each vertex.
std::vector<int> blockOrder(int n, const std::vector<std::pair<int, int>>& links) {
  std::vector<int> count(n + 1, 0);
  for (const auto& l : links)
    if (l.first != l.second) ++count[l.first + 1], ++count[l.second + 1];
  for (int k = 0; k < n; ++k) count[k + 1] += count[k];
  std::vector<int> adjacent(count[n]), fill(count.begin(), count.end() - 1);
  for (const auto& l : links)
    if (l.first != l.second) adjacent[fill[l.first]++] = l.second, adjacent[fill[l.second]++] = l.first;
  std::vector<int> order(n), position(n);
  // Parallel edges give duplicate entries, which AMD accepts (AMD_OK_BUT_JUMBLED); on failure keep the file's order.
  const int status = n > 0 ? amd_order(n, count.data(), adjacent.data(), order.data(), nullptr, nullptr) : AMD_OK;
  if (status != AMD_OK && status != AMD_OK_BUT_JUMBLED)
    for (int k = 0; k < n; ++k) order[k] = k;
  for (int k = 0; k < n; ++k) position[order[k]] = k;
  return position;
}

// The upper triangle of a symmetric matrix of s x s blocks (one block row and column per free vertex), its pattern
// built once from the links between vertices: column s*c+q holds the rows of the blocks above the diagonal in
// column c (sorted), then the diagonal block's rows 0..q. Each iteration then only refills the values.
class BlockPattern {
 public:
  BlockPattern(int blocks, int s, const std::vector<std::pair<int, int>>& links)
      : s_(s), rows_of_(blocks), outer_(s * blocks + 1, 0) {
    for (const auto& l : links)
      if (l.first != l.second) rows_of_[std::max(l.first, l.second)].push_back(std::min(l.first, l.second));
    for (int c = 0; c < blocks; ++c) {
      auto& v = rows_of_[c];
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
      for (int q = 0; q < s; ++q) outer_[s * c + q + 1] = outer_[s * c + q] + s * static_cast<int>(v.size()) + q + 1;
    }
  }
  // A matrix with this pattern and zero values.
  Eigen::SparseMatrix<double> matrix() const {
    const int n = static_cast<int>(outer_.size()) - 1;
    Eigen::SparseMatrix<double> m(n, n);
    m.resizeNonZeros(outer_[n]);
    std::copy(outer_.begin(), outer_.end(), m.outerIndexPtr());
    int* inner = m.innerIndexPtr();
    for (int c = 0; c < static_cast<int>(rows_of_.size()); ++c)
      for (int q = 0; q < s_; ++q) {
        int k = outer_[s_ * c + q];
        for (int rb : rows_of_[c])
          for (int a = 0; a < s_; ++a) inner[k++] = s_ * rb + a;
        for (int a = 0; a <= q; ++a) inner[k++] = s_ * c + a;
      }
    std::fill(m.valuePtr(), m.valuePtr() + outer_[n], 0.0);
    return m;
  }
  // Value index of entry (a, q) of diagonal block b (a <= q).
  int diagonal(int b, int a, int q) const { return outer_[s_ * b + q] + s_ * static_cast<int>(rows_of_[b].size()) + a; }
  // Value index of entry (a, q) of the block (lo, hi), lo < hi: row s*lo+a, column s*hi+q.
  int offDiagonal(int lo, int hi, int a, int q) const { return outer_[s_ * hi + q] + s_ * position(lo, hi) + a; }
  int position(int lo, int hi) const {
    const auto& v = rows_of_[hi];
    return static_cast<int>(std::lower_bound(v.begin(), v.end(), lo) - v.begin());
  }
  int outer(int column) const { return outer_[column]; }
  int blockSize() const { return s_; }

 private:
  int s_;
  std::vector<std::vector<int>> rows_of_;
  std::vector<int> outer_;
};
}  // namespace

std::unique_ptr<SparseSpdSolver> makeCholmodSolver() {
  return std::unique_ptr<SparseSpdSolver>(new CachedSolver<CholmodLlt>("CHOLMOD supernodal LLt"));
}
std::unique_ptr<SparseSpdSolver> makeCholmodLdltSolver() {
  return std::unique_ptr<SparseSpdSolver>(new CachedSolver<CholmodLdlt>("CHOLMOD simplicial LDLt"));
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

namespace {

// linearInitialization with the free vertices' fill-reducing order given (their positions, free vertices counted
// in the map's order), or computed here if null.
bool linearInitializationOrdered(PoseGraph2D* graph, const std::vector<int>* order) {
  PoseGraph2D& g = *graph;
  if (g.vertices.size() < 2) return false;
  // Dense indices: every vertex by its place in the (ordered) map, the free ones also by their unknown's index.
  const int nv = static_cast<int>(g.vertices.size());
  std::unordered_map<int, int> dense;
  dense.reserve(2 * nv);
  std::vector<Eigen::Vector3d*> vertex;
  vertex.reserve(nv);
  for (auto& v : g.vertices) {
    dense[v.first] = static_cast<int>(vertex.size());
    vertex.push_back(&v.second);
  }
  std::vector<char> is_fixed(nv, 0);
  if (g.fixed.empty()) is_fixed[0] = 1;
  for (int f : g.fixed) is_fixed[dense.at(f)] = 1;
  std::vector<int> unknown(nv, -1);  // per dense vertex: its unknown's index (fill-reducing order), -1 if fixed
  int n = 0;
  for (int k = 0; k < nv; ++k)
    if (!is_fixed[k]) unknown[k] = n++;
  struct E {
    int from, to;
    const PoseGraphEdge* e;
  };
  std::vector<E> edges;
  edges.reserve(g.edges.size());
  for (const auto& e : g.edges) edges.push_back({dense.at(e.from), dense.at(e.to), &e});
  {
    std::vector<int> computed;
    if (!order) {
      std::vector<std::pair<int, int>> links;
      for (const E& e : edges)
        if (unknown[e.from] >= 0 && unknown[e.to] >= 0) links.emplace_back(unknown[e.from], unknown[e.to]);
      computed = blockOrder(n, links);
      order = &computed;
    }
    for (int k = 0; k < nv; ++k)
      if (unknown[k] >= 0) unknown[k] = (*order)[unknown[k]];
  }
  // 1. Orientations. The wrap of each edge is read off orientations composed along a breadth-first spanning tree of
  // the measurements (as LAGO does), which is consistent by construction whatever the initial guess is.
  std::vector<double> tree(nv, 0.0);
  {
    std::vector<int> start(nv + 1, 0), next(2 * edges.size());  // adjacency in compressed rows: edge k as 2k, 2k+1
    std::vector<double> turn(2 * edges.size());
    for (const E& e : edges) ++start[e.from + 1], ++start[e.to + 1];
    for (int k = 0; k < nv; ++k) start[k + 1] += start[k];
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (const E& e : edges) {
      next[fill[e.from]] = e.to, turn[fill[e.from]++] = e.e->measurement.z();
      next[fill[e.to]] = e.from, turn[fill[e.to]++] = -e.e->measurement.z();
    }
    std::vector<char> seen(nv, 0);
    std::vector<int> queue;
    queue.reserve(nv);
    for (int k = 0; k < nv; ++k)
      if (is_fixed[k]) tree[k] = vertex[k]->z(), seen[k] = 1, queue.push_back(k);
    for (size_t q = 0; q < queue.size(); ++q) {
      const int u = queue[q];
      for (int a = start[u]; a < start[u + 1]; ++a)
        if (!seen[next[a]]) seen[next[a]] = 1, tree[next[a]] = tree[u] + turn[a], queue.push_back(next[a]);
    }
    for (int k = 0; k < nv; ++k)
      if (!seen[k]) tree[k] = vertex[k]->z();  // not connected to the gauge: keep the guess
  }
  std::vector<std::pair<int, int>> links;  // between free vertices, in unknowns
  links.reserve(edges.size());
  for (const E& e : edges)
    if (unknown[e.from] >= 0 && unknown[e.to] >= 0) links.emplace_back(unknown[e.from], unknown[e.to]);
  const BlockPattern pattern1(n, 1, links);
  Eigen::SparseMatrix<double> h = pattern1.matrix();
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  {
    double* value = h.valuePtr();
    for (const E& e : edges) {
      const int i = unknown[e.from], j = unknown[e.to];
      const double z = e.e->measurement.z();
      const double k = std::round((tree[e.to] - tree[e.from] - z) / (2.0 * M_PI));
      const double d = z + 2.0 * M_PI * k;  // theta_j - theta_i = d
      const double w = std::max(e.e->information(2, 2), 1e-12);
      if (i >= 0) {
        value[pattern1.diagonal(i, 0, 0)] += w;
        b[i] -= w * d;
      }
      if (j >= 0) {
        value[pattern1.diagonal(j, 0, 0)] += w;
        b[j] += w * d;
      }
      if (i >= 0 && j >= 0 && i != j) value[pattern1.offDiagonal(std::min(i, j), std::max(i, j), 0, 0)] -= w;
      if (i < 0 && j >= 0) b[j] += w * vertex[e.from]->z();
      if (j < 0 && i >= 0) b[i] += w * vertex[e.to]->z();
    }
  }
  Eigen::VectorXd theta;
  auto solver = makeCholmodLdltSolver();
  solver->setPreordered(true);
  if (!solver->solve(h, b, &theta)) return false;
  std::vector<double> angle(nv);
  for (int k = 0; k < nv; ++k) angle[k] = unknown[k] < 0 ? vertex[k]->z() : theta[unknown[k]];
  // 2. Positions, with the orientations fixed: t_j - t_i = R(theta_i) z_t, weighted by the rotated translational
  // information.
  const BlockPattern pattern2(n, 2, links);
  Eigen::SparseMatrix<double> hp = pattern2.matrix();
  Eigen::VectorXd bp = Eigen::VectorXd::Zero(2 * n);
  {
    double* value = hp.valuePtr();
    for (const E& e : edges) {
      const int i = unknown[e.from], j = unknown[e.to];
      const double c = std::cos(angle[e.from]), s = std::sin(angle[e.from]);
      Eigen::Matrix2d r;
      r << c, -s, s, c;
      const Eigen::Vector2d d = r * e.e->measurement.head<2>();
      const Eigen::Matrix2d w = r * e.e->information.topLeftCorner<2, 2>() * r.transpose();
      if (i >= 0) {
        for (int a = 0; a < 2; ++a)
          for (int q = a; q < 2; ++q) value[pattern2.diagonal(i, a, q)] += w(a, q);
        bp.segment<2>(2 * i) -= w * d;
      }
      if (j >= 0) {
        for (int a = 0; a < 2; ++a)
          for (int q = a; q < 2; ++q) value[pattern2.diagonal(j, a, q)] += w(a, q);
        bp.segment<2>(2 * j) += w * d;
      }
      if (i >= 0 && j >= 0 && i != j) {
        const int lo = std::min(i, j), hi = std::max(i, j), p = pattern2.position(lo, hi);
        for (int a = 0; a < 2; ++a)
          for (int q = 0; q < 2; ++q) value[pattern2.outer(2 * hi + q) + 2 * p + a] -= w(a, q);
      }
      if (i < 0 && j >= 0) bp.segment<2>(2 * j) += w * vertex[e.from]->head<2>();
      if (j < 0 && i >= 0) bp.segment<2>(2 * i) += w * vertex[e.to]->head<2>();
    }
  }
  Eigen::VectorXd pos;
  auto solver2 = makeCholmodLdltSolver();
  solver2->setPreordered(true);
  if (!solver2->solve(hp, bp, &pos)) return false;
  for (int k = 0; k < nv; ++k) {
    if (unknown[k] < 0) continue;
    *vertex[k] = Eigen::Vector3d(pos[2 * unknown[k]], pos[2 * unknown[k] + 1], wrapAngle(angle[k]));
  }
  return true;
}

}  // namespace

bool linearInitialization(PoseGraph2D* graph) { return linearInitializationOrdered(graph, nullptr); }

PoseGraphOptimizer::PoseGraphOptimizer(const PoseGraphOptimizerOptions& options,
                                       std::unique_ptr<SparseSpdSolver> solver)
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
  // Index every vertex densely, the free ones also by their block in the system; fixed ones (the gauge) are left
  // out of it.
  std::vector<int> fixed = g.fixed;
  if (fixed.empty()) fixed.push_back(g.vertices.begin()->first);
  std::unordered_map<int, int> dense;
  dense.reserve(2 * g.vertices.size());
  std::vector<Eigen::Vector3d*> vertex;
  std::vector<int> free_index;  // per dense vertex: its index among the free ones, or -1 if fixed
  int free_count = 0;
  for (auto& v : g.vertices) {
    dense[v.first] = static_cast<int>(vertex.size());
    vertex.push_back(&v.second);
    const bool is_fixed = std::find(fixed.begin(), fixed.end(), v.first) != fixed.end();
    free_index.push_back(is_fixed ? -1 : free_count++);
  }
  // The unknowns in a fill-reducing order of the vertices, so that the solver neither orders nor permutes.
  std::vector<std::pair<int, int>> links;
  links.reserve(g.edges.size());
  for (const auto& e : g.edges) {
    const int fi = free_index[dense.at(e.from)], fj = free_index[dense.at(e.to)];
    if (fi >= 0 && fj >= 0) links.emplace_back(fi, fj);
  }
  const std::vector<int> position = blockOrder(free_count, links);
  std::vector<Eigen::Vector3d*> state(free_count);
  std::vector<int> block_of(vertex.size(), -1);  // per dense vertex: the first row of its block, or -1 if fixed
  for (size_t k = 0; k < vertex.size(); ++k)
    if (free_index[k] >= 0) {
      block_of[k] = 3 * position[free_index[k]];
      state[position[free_index[k]]] = vertex[k];
    }
  solver_->setPreordered(true);
  const int n = free_count * 3;
  struct EdgeRef {
    const PoseGraphEdge* e;
    int vi, vj;     // dense vertex indices
    int bi, bj;     // first row of each vertex's block, -1 if fixed
    double cz, sz;  // cos and sin of the measured heading change
  };
  std::vector<EdgeRef> edges;
  edges.reserve(g.edges.size());
  for (const auto& e : g.edges) {
    const int vi = dense.at(e.from), vj = dense.at(e.to);
    edges.push_back({&e, vi, vj, block_of[vi], block_of[vj], std::cos(e.measurement.z()), std::sin(e.measurement.z())});
  }
  // cos and sin of every vertex's heading, refreshed once per evaluation (each vertex is in several edges).
  std::vector<Eigen::Vector2d> cs(vertex.size());
  auto refresh_cs = [&]() {
    for (size_t k = 0; k < vertex.size(); ++k)
      cs[k] = Eigen::Vector2d(std::cos(vertex[k]->z()), std::sin(vertex[k]->z()));
  };
  // The edge error of edgeError() from the cached cosines; also the Jacobians (edgeJacobians()) if asked.
  auto error = [&](const EdgeRef& r, Eigen::Matrix3d* ji, Eigen::Matrix3d* jj) {
    const Eigen::Vector3d& xi = *vertex[r.vi];
    const Eigen::Vector3d& xj = *vertex[r.vj];
    const double ci = cs[r.vi].x(), si = cs[r.vi].y();
    const double dx = xj.x() - xi.x(), dy = xj.y() - xi.y();
    const Eigen::Vector3d& z = r.e->measurement;
    const double lx = ci * dx + si * dy - z.x(), ly = -si * dx + ci * dy - z.y();
    if (ji) {
      // a = Rz^T Ri^T; d e_t / d theta_i = Rz^T dRi^T/dtheta (tj - ti).
      const double a00 = r.cz * ci - r.sz * si, a01 = r.cz * si + r.sz * ci;  // rows (a00, a01), (-a01, a00)
      const double px = -si * dx + ci * dy, py = -ci * dx - si * dy;
      ji->setZero();
      jj->setZero();
      (*ji)(0, 0) = -a00, (*ji)(0, 1) = -a01, (*ji)(1, 0) = a01, (*ji)(1, 1) = -a00;
      (*ji)(0, 2) = r.cz * px + r.sz * py, (*ji)(1, 2) = -r.sz * px + r.cz * py, (*ji)(2, 2) = -1.0;
      (*jj)(0, 0) = a00, (*jj)(0, 1) = a01, (*jj)(1, 0) = -a01, (*jj)(1, 1) = a00, (*jj)(2, 2) = 1.0;
    }
    return Eigen::Vector3d(r.cz * lx + r.sz * ly, -r.sz * lx + r.cz * ly, wrapAngle(xj.z() - xi.z() - z.z()));
  };
  auto total_chi2 = [&]() {
    refresh_cs();
    double s = 0.0;
    for (const EdgeRef& r : edges) {
      const Eigen::Vector3d err = error(r, nullptr, nullptr);
      s += robustCost(err.dot(r.e->information * err), r.e->huber_width);
    }
    return s;
  };

  // The sparsity pattern is fixed: built once, with each edge's places in the value array of H (its upper
  // triangle), so that each iteration only refills the values.
  std::vector<std::pair<int, int>> block_links;
  block_links.reserve(edges.size());
  for (const EdgeRef& r : edges)
    if (r.bi >= 0 && r.bj >= 0) block_links.emplace_back(r.bi / 3, r.bj / 3);
  const BlockPattern pattern(n / 3, 3, block_links);
  Eigen::SparseMatrix<double> h = pattern.matrix();
  struct Slots {
    int ii[9], jj[9], ij[9];
  };  // value index of each entry of the blocks (i,i), (j,j), (min,max)
  std::vector<Slots> slots(edges.size());
  for (size_t k = 0; k < edges.size(); ++k) {
    const EdgeRef& r = edges[k];
    const int lo = std::min(r.bi, r.bj) / 3, hi = std::max(r.bi, r.bj) / 3;
    const bool off = r.bi >= 0 && r.bj >= 0 && r.bi != r.bj;
    const int p = off ? pattern.position(lo, hi) : -1;
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) {
        slots[k].ii[3 * a + c] = r.bi >= 0 && a <= c ? pattern.diagonal(r.bi / 3, a, c) : -1;
        slots[k].jj[3 * a + c] = r.bj >= 0 && a <= c ? pattern.diagonal(r.bj / 3, a, c) : -1;
        slots[k].ij[3 * a + c] = off ? pattern.outer(3 * hi + c) + 3 * p + a : -1;
      }
  }
  std::vector<int> diagonal_slot(n);
  for (int k = 0; k < n; ++k) diagonal_slot[k] = pattern.outer(k + 1) - 1;  // last in its column
  Eigen::VectorXd b(n), dx(n), diag(n);
  Eigen::SparseMatrix<double> damped = h;
  auto linearise = [&]() {
    refresh_cs();
    double* value = h.valuePtr();
    std::fill(value, value + h.nonZeros(), 0.0);
    b.setZero();
    for (size_t k = 0; k < edges.size(); ++k) {
      const EdgeRef& r = edges[k];
      Eigen::Matrix3d ji, jj;
      const Eigen::Vector3d err = error(r, &ji, &jj);
      if (options_.local_parametrisation) {
        // x (+) d = (t + R(theta) d_t, theta + d_theta), as g2o's SE2 vertex: d e / d d = d e / d x * diag(R, 1).
        auto local = [](const Eigen::Vector2d& c_s, Eigen::Matrix3d* j) {
          const Eigen::Vector3d c0 = j->col(0), c1 = j->col(1);
          j->col(0) = c_s.x() * c0 + c_s.y() * c1;
          j->col(1) = -c_s.y() * c0 + c_s.x() * c1;
        };
        local(cs[r.vi], &ji);
        local(cs[r.vj], &jj);
      }
      // Iteratively reweighted least squares for a Huber edge: its information scaled by rho'(chi2).
      Eigen::Matrix3d om = r.e->information;
      if (r.e->huber_width > 0.0) {
        const double c2 = err.dot(om * err), w = r.e->huber_width;
        if (c2 > w * w) om *= w / std::sqrt(c2);
      }
      const Eigen::Matrix3d oji = om * ji, ojj = om * jj;
      const Eigen::Vector3d oe = om * err;
      auto add = [&](const int* at, const Eigen::Matrix3d& blk) {
        for (int a = 0; a < 3; ++a)
          for (int c = 0; c < 3; ++c)
            if (at[3 * a + c] >= 0) value[at[3 * a + c]] += blk(a, c);
      };
      if (r.bi >= 0) {
        add(slots[k].ii, ji.transpose() * oji);
        b.segment<3>(r.bi) -= ji.transpose() * oe;
      }
      if (r.bj >= 0) {
        add(slots[k].jj, jj.transpose() * ojj);
        b.segment<3>(r.bj) -= jj.transpose() * oe;
      }
      if (r.bi >= 0 && r.bj >= 0 && r.bi != r.bj)
        add(slots[k].ij, r.bi < r.bj ? Eigen::Matrix3d(ji.transpose() * ojj) : Eigen::Matrix3d(jj.transpose() * oji));
    }
    for (int k = 0; k < n; ++k) diag[k] = value[diagonal_slot[k]];
  };

  res.initial_chi2 = total_chi2();
  // The linear start is used even where its chi2 is higher than the guess's: its orientations are consistent with
  // the measurements, which is what keeps the iteration out of the local minima of a poor guess (MITb, INTEL).
  if (options_.linear_initialization && !linearInitializationOrdered(&g, &position))
    res.message = "linear initialisation singular; ";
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
    std::copy(h.valuePtr(), h.valuePtr() + h.nonZeros(), damped.valuePtr());
    if (lm && lambda > 0.0)
      for (int k = 0; k < n; ++k) damped.valuePtr()[diagonal_slot[k]] += lambda * damping(k);
    ++res.iterations;
    const bool ok = solver_->solve(damped, b, &dx);
    if (!ok) {
      if (!lm) {
        res.error = "the normal equations are not positive definite";
        break;
      }
      if (lambda == 0.0) lambda = options_.damping_on_rejection * lambda_scale;
      lambda *= nu;
      nu *= 2.0;
      if (++rejected > options_.max_rejected_steps) {
        res.error = "the normal equations stayed singular under damping";
        break;
      }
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
      if (std::abs(gain) <= options_.relative_chi2_tolerance * current) {
        res.converged = true;
        break;
      }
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
      if (improvement <= options_.relative_chi2_tolerance) {
        res.converged = true;
        break;
      }
      linearise();
    } else {
      for (size_t k = 0; k < state.size(); ++k) *state[k] = backup[k];
      if (lambda == 0.0) lambda = options_.damping_on_rejection * lambda_scale;
      lambda *= nu;
      nu *= 2.0;
      if (++rejected > options_.max_rejected_steps) {
        res.converged = true;
        res.message += "no further decrease; ";
        break;
      }
    }
  }
  res.final_chi2 = current;
  res.message += res.converged ? "converged" : "iteration limit";
  return res;
}

}  // namespace rescue_slam
