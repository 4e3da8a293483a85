// Follows a planned path on the local grid with a differential-drive robot (thesis 6.2.1: targets re-planned
// continuously, which gives reactive obstacle avoidance): pure pursuit on a look-ahead point, turning on the spot
// for large heading errors, stopping where the path no longer clears an obstacle, and backing out when the robot
// makes no progress (wedged). ROS-free.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rescue_explore/local_navigation.h"

namespace rescue_explore {

struct PathFollowerOptions {
  double max_speed = 0.3;           // m/s forward
  double max_turn_rate = 0.8;       // rad/s
  double lookahead = 0.35;          // m along the path
  double turn_in_place = 0.7;       // rad of heading error above which the robot turns on the spot
  double goal_tolerance = 0.15;     // m: the path's end counts as reached this close
  double blocked_occupancy = 0.65;  // a path cell this occupied ahead (within check_distance) stops the robot
  double check_distance = 0.4;      // m of path ahead checked for obstacles
  double stuck_time = 4.0;          // s with less than stuck_progress of motion while commanded: wedged
  double stuck_progress = 0.05;     // m
  double backout_time = 1.5;        // s of backing out when wedged
  double backout_speed = 0.1;       // m/s
};

struct FollowCommand {
  double v = 0.0, omega = 0.0;  // m/s, rad/s
  enum State { IDLE, FOLLOWING, TURNING, BLOCKED, BACKING_OUT, ARRIVED } state = IDLE;
  std::string note;
};
const char* followStateName(FollowCommand::State s);

// The Lurker's tracks are relays (rescue_msgs/LurkerCommand: each -1, 0 or +1): a command becomes forward, backward,
// a spin on the spot (turn rates of at least spin_rate, or a turn without forward speed) or a stop.
struct TrackCommand {
  int left = 0, right = 0;
};
TrackCommand trackCommandFor(const FollowCommand& c, double spin_rate);

class PathFollower {
 public:
  explicit PathFollower(const PathFollowerOptions& options = PathFollowerOptions()) : o_(options) {}

  // A new path (map coordinates of its points, from the robot's position on); empty: stop.
  void setPath(const std::vector<Eigen::Vector2d>& path);
  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  // One control step at time t (s) for the robot at pose (x, y, theta); grid (optional, may be empty) for the
  // obstacle check ahead.
  FollowCommand update(double t, const Eigen::Vector3d& pose, const PlanningGrid& grid);
  bool backingOut() const { return backout_until_ > last_t_; }

 private:
  PathFollowerOptions o_;
  std::vector<Eigen::Vector2d> path_;
  double last_t_ = -1e9;
  double backout_until_ = -1e9;
  // Progress watch: the pose at the start of the window (kUnset: starts at the next step).
  static constexpr double kUnset = -1e300;
  double watch_t_ = kUnset;
  Eigen::Vector2d watch_xy_ = Eigen::Vector2d::Zero();
  double watch_theta_ = 0.0;
};

}  // namespace rescue_explore
