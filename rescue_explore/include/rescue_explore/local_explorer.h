// One robot's local exploration (thesis 6.2, SPEC.md §5.1-5.3): on its rolling planning grid it picks the frontier
// of best utility (heading inertia against the visits that tags remember), plans to it with A* (eq 6.1, teammate
// costs), re-plans continuously, follows the path, writes its visited poses into the tags it passes and releases
// tags by the deployment policy. With no frontier left it reports it is done and returns to its start along its own
// trail. A global task (a tag to go to, from the monitoring agent) takes precedence over local exploration.
// Everything is in the robot's odometry frame; the tags' memories are in north-aligned axes (odom_heading rotates
// between them). ROS-free: the nodelet (rescue_explore/LocalExplorer) feeds it grids, poses, reads and time.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rescue_explore/deployment.h"
#include "rescue_explore/local_navigation.h"
#include "rescue_explore/path_follower.h"
#include "rescue_explore/pose_memory.h"

namespace rescue_explore {

struct LocalExplorerOptions {
  GridPathOptions path;
  FrontierOptions frontier{0.5, 3, 25, true};  // free: below 0.5 in the inflated planning copy; the
                                               // free border of the rolling grid is a frontier too
  UtilityOptions utility;
  PathFollowerOptions follow;
  PoseMemoryOptions memory;
  DeploymentOptions deploy;
  double target_period = 1.0;          // s between frontier choices (thesis: targets at 1 Hz)
  double commitment = 0.3;             // utility added to the frontier at the current target (within 0.5 m), so that
                                       // two near-equal frontiers do not make the robot turn back and forth
  double replan_period = 0.2;          // s between A* re-plans (5 Hz)
  double trail_spacing = 0.25;         // m between two recorded poses of the robot's own trail
  double trail_seen_radius = 1.0;      // m: a frontier this close to the robot's older trail was seen already
  double trail_recent = 3.0;           // m of the latest trail not counted as "older" (the robot's surroundings)
  double done_after = 10.0;            // s without any reachable frontier before the robot counts itself done
  double home_tolerance = 0.3;         // m from the start at which the return ends
  double revisit_distance = 1.5;       // m the robot must have left a tag before a read counts as a new visit
  double odom_heading = 0.0;           // rad, heading of the odometry frame's x axis in the map (north-aligned tags)
  double deploy_period = 0.5;          // s between deployment decisions
  double give_way_distance = 0.8;      // m: a higher-priority teammate this close ahead (within 75 deg) stops the robot
  double global_goal_tolerance = 0.5;  // m from a global task's tag at which it is reached (in antenna range)
  double priority_shuffle_time = 10.0;  // s of giving way after which the robot takes precedence (thesis: the
                                        // priorities are shuffled after 10 s blocked; a teammate standing still
                                        // on the path would otherwise hold it for ever)
  double precedence_time = 10.0;        // s the robot then ignores the give-way rule (teammate costs still apply)
  double safety_distance = 0.5;         // m: never a motion toward any teammate closer than this (two footprints
                                        // of 0.2 m and a margin)
};

struct LrsTag {
  std::string uid;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // odom frame, m (the antenna centre at the first read)
  PoseMemory memory;
  double last_read = 0.0;
  Eigen::Vector2d last_read_position = Eigen::Vector2d::Zero();
};

struct ExplorerStatus {
  enum Mode { WAITING, EXPLORING, GLOBAL_TASK, RETURNING, DONE } mode = WAITING;
  std::string note;                       // why (the last choice's or failure's reason)
  std::vector<Frontier> frontiers;        // of the last choice
  std::optional<Eigen::Vector2d> target;  // odom frame
  std::vector<Eigen::Vector2d> path;      // odom frame, the current plan
  FollowCommand command;
  int choices = 0, replans = 0, plan_failures = 0;
};
const char* explorerModeName(ExplorerStatus::Mode m);

class LocalExplorer {
 public:
  explicit LocalExplorer(const LocalExplorerOptions& options);

  const LocalExplorerOptions& options() const { return o_; }
  void setGrid(const PlanningGrid& grid);
  // Teammates' positions (odom frame) for the planner's teammate cost; those flagged in `gives_way_to` have a higher
  // priority: the robot stops for them when they are close ahead (thesis 6.2.1).
  void setTeammates(const std::vector<Eigen::Vector2d>& positions, const std::vector<bool>& gives_way_to = {}) {
    teammates_ = positions;
    gives_way_to_ = gives_way_to;
  }

  // The robot read tag `uid` at time t with its pose: true if this read is a visit (the first read, or after the
  // robot had left the tag by revisit_distance), after which the nodelet reads the tag's memory and writes back
  // memoryForVisit's result.
  bool tagRead(const std::string& uid, double t, const Eigen::Vector3d& pose);
  // The memory found on the tag (nothing: blank, unreadable or foreign; the robot still adds its own visits).
  // Returns the merged memory to write: what was on the tag plus this robot's trail cells within the radius, each
  // cell counted once per visit; nothing if the tag is no longer in the local set (the robot has moved on).
  std::optional<PoseMemory> memoryForVisit(const std::string& uid, const std::optional<PoseMemory>& on_tag);
  const std::map<std::string, LrsTag>& lrs() const { return lrs_; }

  // A global task: drive to this point (odom frame); clear with std::nullopt (back to local exploration).
  void setGlobalGoal(const std::optional<Eigen::Vector2d>& goal);
  bool globalGoalReached() const { return global_reached_; }
  bool hasGlobalGoal() const { return global_goal_.has_value(); }

  // Whether the tag `uid` of the LRS borders unexplored space, for the monitoring agent's frontier tags: a frontier
  // of the last choice lies within `radius` of it and no remembered visit lies within trail_seen_radius of that
  // frontier. Nothing unless the robot is exploring (its frontiers are current) or if the tag is not in the LRS.
  std::optional<bool> tagBordersFrontier(const std::string& uid, double radius) const;

  // One control step: returns the command and keeps the status.
  FollowCommand step(double t, const Eigen::Vector3d& pose);
  const ExplorerStatus& status() const { return status_; }
  // How often the robot took precedence after giving way for priority_shuffle_time.
  int priorityShuffles() const { return shuffles_; }

  // The deployment decision at this step (every deploy_period), given the tags the robot knows beyond its LRS
  // (e.g. from the topological map, odom frame) and how many it carries.
  std::optional<DeploymentDecision> deployment(double t, const Eigen::Vector3d& pose,
                                               const std::vector<Eigen::Vector2d>& other_tags, int tags_left);
  // The visited poses the utility weighs: every LRS tag's memory, in the odom frame.
  std::vector<VisitedPose> visitedPoses() const;
  const std::vector<Eigen::Vector2d>& trail() const { return trail_; }

 private:
  Eigen::Vector2d toNorth(const Eigen::Vector2d& odom_offset) const;
  Eigen::Vector2d fromNorth(const Eigen::Vector2d& north_offset) const;
  void chooseTarget(double t, const Eigen::Vector3d& pose);
  Eigen::Vector2d localAim(const Eigen::Vector2d& from, const Eigen::Vector2d& goal) const;
  void safetyStop(const Eigen::Vector3d& pose, FollowCommand* c) const;
  bool replan(const Eigen::Vector3d& pose);
  void pruneLrs(const Eigen::Vector2d& position);
  size_t recent_trail_points() const { return static_cast<size_t>(o_.trail_recent / o_.trail_spacing); }

  LocalExplorerOptions o_;
  PlanningGrid grid_;
  bool have_grid_ = false;
  std::vector<Eigen::Vector2d> teammates_;
  std::vector<bool> gives_way_to_;
  std::map<std::string, LrsTag> lrs_;
  std::vector<Eigen::Vector2d> trail_;
  PathFollower follower_;
  ExplorerStatus status_;
  std::optional<Eigen::Vector2d> global_goal_;
  bool global_reached_ = false;
  double last_choice_ = -1e300, last_replan_ = -1e300, last_deploy_ = -1e300, no_frontier_since_ = -1.0;
  size_t home_index_ = 0;  // trail index aimed at on the way home
  double no_path_since_ = -1.0, free_backout_until_ = -1e300;
  double giving_way_since_ = -1.0, precedence_until_ = -1e300;
  int shuffles_ = 0;
};

}  // namespace rescue_explore
