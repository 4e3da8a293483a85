// A 2D pose graph (SE(2) vertices, relative-pose edges with information matrices), its g2o text format, and a sparse
// Gauss-Newton / Levenberg-Marquardt optimiser whose normal equations go to a pluggable linear solver (CHOLMOD
// supernodal Cholesky by default). ROS-free: Eigen and SuiteSparse.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace rescue_slam {

struct PoseGraphEdge {
  int from = 0, to = 0;                                   // vertex ids
  Eigen::Vector3d measurement = Eigen::Vector3d::Zero();  // pose of `to` in the frame of `from`: x, y (m), theta (rad)
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  // Huber kernel on this edge: beyond a Mahalanobis error of huber_width (sqrt of e^T Omega e) the edge's cost grows
  // linearly, not quadratically, so one false loop closure cannot bend the whole graph. 0: plain least squares.
  // (Not part of the g2o text format.)
  double huber_width = 0.0;
};

struct PoseGraph2D {
  std::map<int, Eigen::Vector3d> vertices;  // id -> (x, y, theta) in the world frame
  std::vector<PoseGraphEdge> edges;
  std::vector<int> fixed;  // ids held constant (gauge); empty = the smallest id
};

// g2o text format: VERTEX_SE2 id x y theta, EDGE_SE2 i j dx dy dtheta I11 I12 I13 I22 I23 I33, FIX id.
// Comment lines (#) and blank lines are skipped. Throws std::runtime_error naming the line and the reason for: binary
// data, a record type other than these three, a malformed or non-finite record, a vertex id given twice, an edge
// from a vertex to itself, an information matrix that is not symmetric positive definite, an edge or FIX naming an
// unknown vertex, and a file without vertices.
PoseGraph2D readG2o(std::istream& in);
PoseGraph2D readG2oFile(const std::string& path);
void writeG2o(const PoseGraph2D& graph, std::ostream& out);

// What keeps the graph from having one optimum, one sentence each (empty: none): vertices not connected through
// edges to a fixed vertex (or, with none fixed, to the smallest id), whose poses are then undetermined; fixed ids
// that name no vertex; edges that name unknown vertices; information matrices that are not positive definite.
std::vector<std::string> poseGraphProblems(const PoseGraph2D& graph);

// g2o's error of one edge: t2v(Z^-1 (Xi^-1 Xj)), with the angle wrapped.
Eigen::Vector3d edgeError(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, const Eigen::Vector3d& z);
// d error / d xi and d error / d xj (3x3 each), analytic.
void edgeJacobians(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, const Eigen::Vector3d& z, Eigen::Matrix3d* ji,
                   Eigen::Matrix3d* jj);
// Sum over edges of e^T Omega e (g2o's chi2).
double chi2(const PoseGraph2D& graph);
// The cost an edge of Mahalanobis error chi2 = e^T Omega e adds under its kernel (huber_width 0: chi2 itself).
double robustCost(double chi2, double huber_width);

// Solves H dx = b for a symmetric positive definite sparse H given by its upper triangle (CHOLMOD's layout: a
// lower one costs a second transpose per factorisation). A solver keeps what it can between calls with the same
// sparsity pattern (CHOLMOD keeps the symbolic factorisation).
class SparseSpdSolver {
 public:
  virtual ~SparseSpdSolver() = default;
  virtual std::string name() const = 0;
  // The matrices to come are already in a fill-reducing order (the optimiser orders its vertices): the solver need
  // not order them again. A solver that cannot take the hint ignores it.
  virtual void setPreordered(bool) {}
  // Returns false if H is not (numerically) positive definite.
  virtual bool solve(const Eigen::SparseMatrix<double>& h, const Eigen::VectorXd& b, Eigen::VectorXd* x) = 0;
};
std::unique_ptr<SparseSpdSolver> makeCholmodLdltSolver();        // simplicial LDL^T (SuiteSparse CHOLMOD; the default)
std::unique_ptr<SparseSpdSolver> makeCholmodAutoSolver();        // CHOLMOD picks simplicial or supernodal LL^T
std::unique_ptr<SparseSpdSolver> makeCholmodSolver();            // supernodal LL^T (SuiteSparse CHOLMOD)
std::unique_ptr<SparseSpdSolver> makeCholmodSimplicialSolver();  // simplicial LL^T (SuiteSparse CHOLMOD)
std::unique_ptr<SparseSpdSolver> makeEigenLdltSolver();          // Eigen's simplicial LDL^T, for comparison

struct PoseGraphOptimizerOptions {
  enum Method { GAUSS_NEWTON, LEVENBERG_MARQUARDT } method = LEVENBERG_MARQUARDT;
  int max_iterations = 100;
  double relative_chi2_tolerance = 1e-9;  // stop when an accepted step improves chi2 by less than this fraction
  enum Damping { LEVENBERG, MARQUARDT } damping = MARQUARDT;  // H + lambda I, or H + lambda diag(H)
  // LM: the first damping (Levenberg: times max diag(H)). 0 starts with Gauss-Newton steps: damping is switched on
  // at the first step that does not decrease chi2 (at damping_on_rejection) and off again when it has decayed.
  double initial_lambda = 0.0;
  double damping_on_rejection = 1e-4;
  bool linear_initialization = true;  // start from linearInitialization() (orientations, then positions)
  bool local_parametrisation = true;  // increments in the vertex's own frame (as g2o), else in the world frame
  int max_rejected_steps = 20;        // LM: give up after this many rejected steps in a row
};

struct PoseGraphOptimizerResult {
  double initial_chi2 = 0.0, final_chi2 = 0.0;  // sums of robustCost() over the edges
  int iterations = 0;                           // linear solves
  int accepted_steps = 0;
  bool converged = false;
  std::string message;
  std::string error;  // non-empty: the graph was not optimised (poseGraphProblems, a singular system)
};

// Replaces the vertex estimates by the two-step linear solution: first the orientations, from the weighted linear
// least-squares problem theta_j - theta_i = z_theta + 2 pi k_ij (the wraps k_ij read off orientations composed along a
// spanning tree of the measurements, so they do not depend on how poor the initial guess is),
// then, with those orientations fixed, the positions from t_j - t_i = R(theta_i) z_t (linear; cf. thesis eq 4.24).
// Returns false (and leaves the graph alone) if a system is singular, e.g. for a disconnected graph.
bool linearInitialization(PoseGraph2D* graph);

class PoseGraphOptimizer {
 public:
  explicit PoseGraphOptimizer(const PoseGraphOptimizerOptions& options = PoseGraphOptimizerOptions(),
                              std::unique_ptr<SparseSpdSolver> solver = makeCholmodLdltSolver());
  // Optimises the vertices of `graph` in place.
  PoseGraphOptimizerResult optimize(PoseGraph2D* graph);

 private:
  PoseGraphOptimizerOptions options_;
  std::unique_ptr<SparseSpdSolver> solver_;
};

}  // namespace rescue_slam
