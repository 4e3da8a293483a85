// Laser loop closure on a pose graph of scan keyframes (issue 19; cf. cartographer's and slam_toolbox's loop
// closure, which the thesis does not have). ROS-free: Eigen, and the pose graph's CHOLMOD back end.
//
// Every agent's scans arrive with the pose its scan matcher (or odometry) gives them in that agent's frame. Every
// keyframe_distance / keyframe_angle a scan becomes a keyframe: a vertex, linked to the agent's previous keyframe by
// the relative pose of the two (information: the compounded covariance of the increments between them). A new
// keyframe looks for loop candidates among older keyframes near its current graph estimate (of any agent; of its own
// only if it has travelled min_loop_travel since, so the scan matcher's own overlap is not counted again). Each
// candidate's submap (the candidate and its neighbours along that agent's path, placed by the graph) is matched with
// the new scan: a correlative search over +-search_xy, +-search_theta on a coarse likelihood field, a finer search,
// and Gauss-Newton on the fine field. A match whose score (mean field value at the scan points) reaches min_score
// becomes a loop edge with a Huber kernel; after every optimisation a loop edge whose error still exceeds
// max_loop_chi2 is removed (the consistency check: a false match disagrees with the odometry chain and the other
// loops) and the graph optimised again without it.
//
// Graph and stamps: candidates are chosen by place, never by time, so agents whose clocks differ close loops alike.
// Each agent's first keyframe is anchored at the pose it gives (the agents' frames are assumed aligned at the start,
// as the station aligns them by the known start poses) -- unless the agent's scans come with pose priors in the
// common frame (at the station: the RFID-SLAM-corrected path): then its keyframes start at the priors, every
// prior_spacing of travel one becomes a unary edge (the prior's errors are smooth along a path, so priors on every
// keyframe would count the same error many times), and the path edges keep the agent's own relative poses.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rescue_slam/pose_graph.h"
#include "rescue_slam/scan_matcher.h"

namespace rescue_slam {

struct LaserLoopClosureOptions {
  double keyframe_distance = 0.5;  // m travelled since the agent's last keyframe
  double keyframe_angle = 0.35;    // rad turned since the agent's last keyframe
  int min_points = 30;             // a scan with fewer usable points cannot be a keyframe (skipped, counted)
  double max_usable_range = 20.0;  // m; longer readings are not used
  double point_spacing = 0.05;     // m between the scan points kept
  Eigen::Vector3d laser_pose = Eigen::Vector3d::Zero();  // laser in the base frame (x m, y m, yaw rad)
  // Odometry edges: the compounded increment covariance, with these floors per keyframe step.
  double odometry_sigma_xy_floor = 0.01;      // m
  double odometry_sigma_theta_floor = 0.002;  // rad
  // Loop candidates.
  double candidate_radius = 3.0;  // m between the graph estimates of the new keyframe and an older one
  double min_loop_travel = 8.0;   // m the same agent travelled between the two keyframes
  int submap_keyframes = 5;       // keyframes each side of the candidate in its submap
  int max_attempts = 2;           // candidate submaps matched per keyframe (nearest first, distinct submaps)
  // Matching.
  double search_xy = 1.0;               // m, half-width of the correlative search window
  double search_theta = 0.35;           // rad (20 deg), half-width in heading
  double search_step_theta = 0.0175;    // rad (1 deg) between headings of the coarse search
  double coarse_cell = 0.10;            // m, coarse likelihood field cell
  double coarse_sigma = 0.15;           // m, its hit std
  double fine_cell = 0.05;              // m, fine likelihood field cell
  double fine_sigma = 0.05;             // m, its hit std
  double min_score = 0.6;               // mean fine-field value (0..1) at the scan points for a loop edge
  double min_hessian_eigenvalue = 1.0;  // a near-singular fit (a featureless corridor) gives no loop edge
  // A match is ambiguous (a corridor, repeated rooms) when a pose ambiguity_distance or ambiguity_angle away from it
  // scores nearly as well in the coarse search: more than max_ambiguity of its score gives no loop edge.
  double ambiguity_distance = 0.3;  // m
  double ambiguity_angle = 0.0873;  // rad (5 deg)
  double max_ambiguity = 0.95;      // 1: no ambiguity test
  // Loop edges.
  double loop_sigma_xy = 0.05;       // m
  double loop_sigma_theta = 0.0087;  // rad (0.5 deg)
  double huber_width = 1.0;          // Mahalanobis error (sqrt chi2) where a loop edge's cost turns linear
  // chi2 above which an optimised loop edge is removed (100: 0.5 m off at loop_sigma_xy). The 3-dof 99.9 % point
  // (16.3) removed true closures of long loops that the Huber kernel had not yet pulled fully shut (CARMEN
  // infinite-corridor: ATE 6.2 m against 4.5 m).
  double max_loop_chi2 = 100.0;
  // finish() (the end of a mission or a log): once the loops are shut, a loop edge whose error in the converged graph
  // exceeds this is removed, the worst first, the graph optimised again after each (16.27: the 3-dof 99.9 % point).
  double final_loop_chi2 = 16.27;
  int max_final_removals = 1000;  // bound on those rounds (each one optimisation)
  double prior_spacing = 5.0;     // m of an agent's travel between keyframes whose pose prior becomes an edge
};

// A pose in the common frame, with its covariance, for addScan (e.g. the RFID-SLAM-corrected pose).
struct LaserPosePrior {
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
};

struct LaserLoopClosureStats {
  int scans = 0;                 // scans given
  int keyframes = 0;             // scans that became keyframes
  int skipped_few_points = 0;    // would-be keyframes with fewer than min_points usable points (NaN, inf, far...)
  int skipped_bad_pose = 0;      // scans whose pose or covariance was not finite
  int candidates = 0;            // candidate keyframes found near new keyframes
  int attempts = 0;              // submap matches run
  int rejected_score = 0;        // matches below min_score or degenerate
  int accepted = 0;              // loop edges added
  int rejected_consistency = 0;  // loop edges removed after optimisation (error above max_loop_chi2)
  int rejected_final = 0;        // removed by finish() (error above final_loop_chi2 in the converged graph)
  int optimisations = 0;
  double seconds_matching = 0.0, seconds_optimising = 0.0;
};

struct LaserKeyframe {
  std::string agent;
  double stamp = 0.0;                                   // s, the agent's clock
  Eigen::Vector3d odom_pose = Eigen::Vector3d::Zero();  // as given (the agent's scan matcher / odometry)
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();       // current graph estimate
  std::vector<Eigen::Vector2d> points;                  // scan points in the base frame
  double travelled = 0.0;                               // m the agent travelled up to this keyframe
  int index = 0;                                        // position in the agent's keyframe list
};

struct LaserLoopEdge {
  int from = 0, to = 0;  // keyframe ids (from: the older one, whose submap was matched)
  Eigen::Vector3d measurement = Eigen::Vector3d::Zero();
  double score = 0.0;
  double sigma_xy = 0.0;   // m, the fit's largest position std (residual variance times the inverse Hessian)
  double ambiguity = 0.0;  // best coarse score away from the match (> ambiguity_distance) over the match's score
  bool forced = false;     // added by addLoopEdge(), not by a match
};

class LaserLoopCloser {
 public:
  explicit LaserLoopCloser(const LaserLoopClosureOptions& options = LaserLoopClosureOptions());

  // One scan of agent, with the pose its base had then in the agent's frame and the covariance of the increment since
  // the agent's previous scan (in that scan's base frame). Returns the keyframe id it became, or -1.
  // With prior, the pose of the scan in the common frame as known otherwise (see above).
  int addScan(const std::string& agent, double stamp, const Eigen::Vector3d& pose,
              const Eigen::Matrix3d& increment_covariance, const LaserScan2D& scan,
              const LaserPosePrior* prior = nullptr);

  // A loop edge between two keyframes as if a match had found it (tests: a false match forced in).
  void addLoopEdge(int from, int to, const Eigen::Vector3d& measurement);
  // Optimises the graph now and removes inconsistent loop edges (runs by itself after a keyframe added loop edges).
  void optimize();
  // The final pass at the end of a mission: optimize(), then remove loop edges inconsistent with the converged graph
  // (final_loop_chi2) one at a time, worst first, optimising after each. The incremental check keeps its loose bound
  // because a long loop is not shut at once; at the end it is, and what still disagrees is a match that was off.
  void finish();

  const std::vector<LaserKeyframe>& keyframes() const { return keyframes_; }
  const std::vector<LaserLoopEdge>& loopEdges() const { return loops_; }  // the loop edges kept
  const LaserLoopClosureStats& stats() const { return stats_; }
  const LaserLoopClosureOptions& options() const { return o_; }
  // The corrected pose of a pose given in agent's frame, through the agent's keyframe nearest before `stamp` (or
  // its first); the pose itself if the agent has no keyframe.
  Eigen::Vector3d correct(const std::string& agent, double stamp, const Eigen::Vector3d& pose) const;

 private:
  struct AgentState {
    std::vector<int> keyframes;  // ids, in order
    Eigen::Vector3d last_pose = Eigen::Vector3d::Zero();
    Eigen::Matrix3d covariance_since_keyframe = Eigen::Matrix3d::Zero();
    Eigen::Vector3d pose_at_keyframe = Eigen::Vector3d::Zero();
    double travelled = 0.0;
    double prior_travelled = -1e300;  // travel at the last prior edge
    bool started = false;
    bool has_priors = false;
  };
  void findLoops(int id);
  bool matchSubmap(int candidate, int id, LaserLoopEdge* edge);
  void optimizeOnce();
  int worstLoopAbove(double chi2) const;  // index in loops_ of the loop edge with the largest error above chi2, or -1

  LaserLoopClosureOptions o_;
  ScanMatcher points_, fine_matcher_;  // point extraction; the fine search and Gauss-Newton refinement
  std::vector<LaserKeyframe> keyframes_;
  std::map<std::string, AgentState> agents_;
  std::vector<PoseGraphEdge> odometry_edges_;
  std::vector<PoseGraphEdge> prior_edges_;  // from kWorld (a fixed vertex at the origin) to keyframes
  static constexpr int kWorld = -1;
  std::vector<LaserLoopEdge> loops_;
  LaserLoopClosureStats stats_;
};

}  // namespace rescue_slam
