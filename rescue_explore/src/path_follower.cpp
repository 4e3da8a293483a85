#include "rescue_explore/path_follower.h"

#include <algorithm>
#include <cmath>

namespace rescue_explore {

TrackCommand trackCommandFor(const FollowCommand& c, double spin_rate) {
  constexpr double kEps = 1e-3;
  if (c.v < -kEps) return {-1, -1};
  const bool turn = std::fabs(c.omega) >= spin_rate || (c.v <= kEps && std::fabs(c.omega) > kEps);
  if (turn) return c.omega > 0.0 ? TrackCommand{-1, 1} : TrackCommand{1, -1};
  if (c.v > kEps) return {1, 1};
  return {};
}

const char* followStateName(FollowCommand::State s) {
  switch (s) {
    case FollowCommand::IDLE: return "idle";
    case FollowCommand::FOLLOWING: return "following";
    case FollowCommand::TURNING: return "turning";
    case FollowCommand::BLOCKED: return "blocked";
    case FollowCommand::BACKING_OUT: return "backing out";
    case FollowCommand::ARRIVED: return "arrived";
  }
  return "?";
}

void PathFollower::setPath(const std::vector<Eigen::Vector2d>& path) {
  if (path_.empty() && !path.empty()) watch_t_ = kUnset;  // a new start: the progress watch begins at the next step
  path_ = path;
}

FollowCommand PathFollower::update(double t, const Eigen::Vector3d& pose, const PlanningGrid& grid) {
  FollowCommand c;
  last_t_ = t;
  const Eigen::Vector2d xy = pose.head<2>();
  if (t < backout_until_) {
    c.state = FollowCommand::BACKING_OUT;
    c.v = -o_.backout_speed;
    return c;
  }
  if (path_.empty()) {
    watch_t_ = kUnset;
    c.state = FollowCommand::IDLE;
    return c;
  }
  if (watch_t_ == kUnset) {
    watch_t_ = t;
    watch_xy_ = xy;
    watch_theta_ = pose.z();
  }
  if ((path_.back() - xy).norm() <= o_.goal_tolerance) {
    path_.clear();
    c.state = FollowCommand::ARRIVED;
    return c;
  }
  // The path point nearest the robot, then the look-ahead point beyond it.
  size_t nearest = 0;
  double best = 1e18;
  for (size_t k = 0; k < path_.size(); ++k) {
    const double d = (path_[k] - xy).squaredNorm();
    if (d < best) best = d, nearest = k;
  }
  // The look-ahead point: the farthest path point within `lookahead` that the robot sees along a clear straight
  // line, so that pure pursuit does not cut a corner the path goes around.
  auto clearLine = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    if (!grid.valid()) return true;
    const double len = (b - a).norm(), step = 0.5 * grid.resolution;
    for (double s = step; s < len; s += step) {
      int i, j;
      const Eigen::Vector2d p = a + (s / len) * (b - a);
      if (grid.cellOf(p, &i, &j) && !grid.unknown(i, j) && grid.occupancy(i, j) >= o_.blocked_occupancy) return false;
    }
    return true;
  };
  size_t ahead = nearest;
  double along = 0.0;
  while (ahead + 1 < path_.size() && along < o_.lookahead) {
    along += (path_[ahead + 1] - path_[ahead]).norm();
    if (!clearLine(xy, path_[ahead + 1])) break;
    ++ahead;
  }
  if (ahead == nearest && ahead + 1 < path_.size()) ++ahead;  // at least the next point
  // Obstacles on the path just ahead (the grid has changed since the plan).
  if (grid.valid()) {
    double checked = 0.0;
    for (size_t k = nearest; k + 1 < path_.size() && checked < o_.check_distance; ++k) {
      checked += (path_[k + 1] - path_[k]).norm();
      int i, j;
      if (grid.cellOf(path_[k + 1], &i, &j) && !grid.unknown(i, j) && grid.occupancy(i, j) >= o_.blocked_occupancy) {
        c.state = FollowCommand::BLOCKED;
        c.note = "an obstacle on the path ahead";
        watch_t_ = kUnset;  // standing for an obstacle is not being wedged
        return c;
      }
    }
  }
  const Eigen::Vector2d target = path_[ahead];
  const double heading = std::atan2(target.y() - xy.y(), target.x() - xy.x());
  const double error = std::remainder(heading - pose.z(), 2.0 * M_PI);
  c.omega = std::clamp(2.0 * error, -o_.max_turn_rate, o_.max_turn_rate);
  if (std::fabs(error) > o_.turn_in_place) {
    c.state = FollowCommand::TURNING;
  } else {
    c.state = FollowCommand::FOLLOWING;
    c.v =
        o_.max_speed * std::max(0.0, std::cos(error)) * std::min(1.0, (path_.back() - xy).norm() / o_.lookahead + 0.3);
  }
  // Progress: commanded but neither moved nor turned for stuck_time -> back out.
  if (t - watch_t_ > o_.stuck_time) {
    const bool moved = (xy - watch_xy_).norm() >= o_.stuck_progress ||
                       std::fabs(std::remainder(pose.z() - watch_theta_, 2.0 * M_PI)) >= 0.2;
    if (!moved) {
      backout_until_ = t + o_.backout_time;
      c.state = FollowCommand::BACKING_OUT;
      c.note = "wedged: backing out";
      c.v = -o_.backout_speed;
      c.omega = 0.0;
    }
    watch_t_ = t;
    watch_xy_ = xy;
    watch_theta_ = pose.z();
  }
  return c;
}

}  // namespace rescue_explore
