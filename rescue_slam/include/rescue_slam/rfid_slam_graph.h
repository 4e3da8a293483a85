// The joint RFID graph at the station (thesis 4.3.1, SPEC 3.7, 3.10), in the per-observation variant: one vertex per
// tag detection (the agent's pose at that moment), a chain of pose-tracking edges per agent from its start vertex,
// and a loop pseudo-edge from every later observation of a tag to its first one (sensor model, eq 4.46). The graph is
// a function of the edges added and the agents' starts alone, not of when it was optimised in between. Start
// vertices (the agents' known entry poses in the map) fix the gauge. Optimised by PoseGraphOptimizer (sparse GN/LM on
// CHOLMOD); marginal covariances of every vertex for display. ROS-free.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rescue_slam/pose_graph.h"

namespace rescue_slam {

struct RfidSlamGraphOptions {
  double detection_radius_robot = 0.20;  // m, d_M of a robot's reader (thesis 4.3.5)
  double detection_radius_human = 0.30;  // m, d_M of a responder's reader
  double loop_sigma_scale = 2.0;         // loop edge position std = scale x d_M (thesis: 2; SPEC A15)
  // Heading std of a loop edge. A tag has no heading: the edge's heading difference can only be the estimate's own
  // at the time it is built, so any real weight on it pins the dead-reckoned heading error in place. SPEC A16
  // suggests 10 and 15 degrees; at the lowest noise level of bench/rfid_slam_sweep they leave twice the error.
  double loop_sigma_theta_robot = 3.0;  // rad
  double loop_sigma_theta_human = 3.0;  // rad
  // Start each optimisation from the linear solution (orientations by least squares on a spanning tree, then
  // positions; thesis eq 4.24) rather than from the last estimate: with heading drifts of tens of degrees the
  // dead-reckoned chain is too far for Gauss-Newton (bench/rfid_slam_sweep, level 0.1: 1.4 vs 4.3 m after).
  bool linear_initialization = true;
  // Incremental re-solve when a few edges arrive after a solve of a graph that already had loops: edges that only
  // extend chains change nothing already solved (their new vertices are placed by composition, the optimum
  // exactly: no iteration); with at most this many new edges, loops among them, the previous solution is the warm
  // start instead of the linear one. More new edges, or the first loops: a full solve. 0: always a full solve.
  int incremental_max_new_edges = 5;
};

struct RfidVertex {
  int id = 0;
  std::string uid;  // tag UID, or "start/<agent>"
  std::string agent;
  double t = 0.0;  // s
  bool start = false;
};

class RfidSlamGraph {
 public:
  explicit RfidSlamGraph(const RfidSlamGraphOptions& options = RfidSlamGraphOptions()) : o_(options) {}

  // Registers an agent with its start pose in the map (the station knows where everyone entered).
  void addAgent(const std::string& agent, const Eigen::Vector3d& start_in_map, bool human);
  bool hasAgent(const std::string& agent) const { return agents_.count(agent) > 0; }
  // An operator's manual alignment of an agent's map (MapAlignment): its start vertex, which anchors its chain, is
  // moved to start_in_map. The agent's vertices are carried along rigidly as the initial guess and its dead-reckoned
  // poses recomposed; the next optimize() is a full solve, in which tags shared with others pull against the move.
  // false for an unknown agent or a non-finite pose.
  bool setStart(const std::string& agent, const Eigen::Vector3d& start_in_map);
  Eigen::Vector3d start(const std::string& agent) const;  // NaN for an unknown agent
  // The agent read tag uid at time t; d is the pose of the new observation in the frame of the agent's previous one
  // (its start for the first), with covariance cov. Returns the new vertex id, or -1 for an unknown agent or
  // non-finite input. A tag seen before (by anyone) also gets a loop edge to its earliest observation (by time).
  int addEdge(const std::string& agent, const std::string& uid, double t, const Eigen::Vector3d& d,
              const Eigen::Matrix3d& cov);

  // Optimises all vertices: incrementally where options allow (see incremental_max_new_edges), else from the linear
  // solution (or the current estimate without linear_initialization). Returns the optimiser's report; iterations
  // 0 and message "incremental: chains extended" when no solve was needed.
  PoseGraphOptimizerResult optimize(const PoseGraphOptimizerOptions& options = PoseGraphOptimizerOptions());
  // The next optimize() is a full solve from the linear solution, whatever came before: its result depends on the
  // edges alone, not on the order and the batches in which they arrived (warm starts do). The station asks for it
  // once the edges stop coming, so a graph fed through a link that held them back ends as a perfect link's would.
  void requireFullSolve() { force_full_solve_ = true; }
  // The last optimize() was a full solve and no edge came after it.
  bool fullySolved() const { return optimized_ && full_solve_edges_ == graph_.edges.size(); }
  // Marginal covariance of every vertex at the current estimate (inverse of the information matrix, blockwise);
  // zero for fixed vertices.
  std::map<int, Eigen::Matrix3d> marginalCovariances() const;

  const PoseGraph2D& graph() const { return graph_; }
  const std::vector<RfidVertex>& vertices() const { return vertices_; }
  // Pose before any optimisation: the agent's chain composed from its start (dead reckoning).
  const Eigen::Vector3d& deadReckonedPose(int id) const { return dead_reckoned_.at(id); }
  Eigen::Vector3d pose(int id) const { return graph_.vertices.at(id); }
  // Vertices of one agent in time order (start first).
  std::vector<int> agentVertices(const std::string& agent) const;
  size_t loopEdges() const { return loop_edges_; }
  bool optimized() const { return optimized_; }

 private:
  double loopHeading(int first, int later) const;  // rad, the loop edge first -> later's heading measurement
  bool earlier(int a, int b) const;                // vertex a observed before b (time, then agent, then id)
  size_t addLoopEdge(int first, int later);        // returns its index in graph_.edges
  struct Agent {
    int last_vertex = -1;
    bool human = false;
    std::vector<int> vertices;
  };
  RfidSlamGraphOptions o_;
  PoseGraph2D graph_;
  std::vector<RfidVertex> vertices_;
  std::map<int, Eigen::Vector3d> dead_reckoned_;
  std::map<std::string, Agent> agents_;
  struct TagObservations {
    int center = -1;            // the earliest observation: every other one has a loop edge from it
    std::vector<size_t> loops;  // into graph_.edges
  };
  std::map<std::string, TagObservations> tags_;     // by uid
  std::vector<size_t> loop_edge_index_;             // into graph_.edges
  size_t edges_at_solve_ = 0, loops_at_solve_ = 0;  // graph size at the last optimisation
  size_t loop_edges_ = 0;
  bool optimized_ = false;
  bool force_full_solve_ = false;  // after a manual alignment, or asked for (requireFullSolve)
  size_t full_solve_edges_ = 0;    // edges at the last full solve
};

}  // namespace rescue_slam
