#include "rescue_slam/odometry_increments.h"

#include <cmath>

namespace rescue_slam {

OdometryIncrement incrementBetween(const Pose2D& from, const Pose2D& to) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double c = std::cos(from.theta), s = std::sin(from.theta);
  OdometryIncrement u;
  u.d = c * dx + s * dy;
  u.lateral = -s * dx + c * dy;
  u.alpha = wrapAngle(to.theta - from.theta);
  return u;
}

OdometryIncrements::Result OdometryIncrements::add(double stamp, const Pose2D& pose, OdometryIncrement* out) {
  if (!std::isfinite(stamp) || !std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta))
    return NON_FINITE;
  if (!started_) {
    started_ = true;
    last_stamp_ = stamp;
    last_ = pose;
    return FIRST;
  }
  if (stamp <= last_stamp_) return OUT_OF_ORDER;
  const OdometryIncrement u = incrementBetween(last_, pose);
  const bool gap = stamp - last_stamp_ > options_.max_gap;
  const bool jump = std::hypot(u.d, u.lateral) > options_.max_step || std::abs(u.alpha) > options_.max_turn;
  last_stamp_ = stamp;
  last_ = pose;
  if (gap) return GAP;
  if (jump) return JUMP;
  *out = u;
  return INCREMENT;
}

}  // namespace rescue_slam
