// Increments u = (d, alpha) of thesis eq 3.3 from any robot's odometry poses (nav_msgs/Odometry on a generic
// robot): what the scan matcher, the dead reckoning and the RFID edge estimator take, so that a robot that is
// neither a Zerg nor a Lurker joins RFID-SLAM with the odometry it already has. ROS-free.
#pragma once

#include "rescue_slam/dead_reckoning.h"

namespace rescue_slam {

struct OdometryIncrementOptions {
  double max_step = 1.0;   // m between two poses: a longer jump is an odometry reset, not motion (dropped)
  double max_turn = 1.57;  // rad between two poses: likewise
  double max_gap = 2.0;    // s between two poses: a longer gap starts over (the increment across it is unknown)
};

struct OdometryIncrement {
  double d = 0.0;        // m along the heading at the start (negative: backwards)
  double alpha = 0.0;    // rad, heading change
  double lateral = 0.0;  // m sideways, which the model u = (d, alpha) cannot carry (a holonomic base's strafe)
};

class OdometryIncrements {
 public:
  enum Result { FIRST, INCREMENT, NON_FINITE, OUT_OF_ORDER, JUMP, GAP };
  explicit OdometryIncrements(const OdometryIncrementOptions& options = OdometryIncrementOptions())
      : options_(options) {}
  // The increment from the last accepted pose to this one (INCREMENT), or why there is none. A pose after a JUMP
  // or a GAP becomes the new start; a NON_FINITE or OUT_OF_ORDER one is dropped and changes nothing.
  Result add(double stamp, const Pose2D& pose, OdometryIncrement* out);
  bool started() const { return started_; }

 private:
  OdometryIncrementOptions options_;
  bool started_ = false;
  double last_stamp_ = 0.0;
  Pose2D last_;
};

// The increment that takes `from` to `to` under the model of eq 3.3 (move d along the heading, then turn alpha):
// d is the motion along from's heading, lateral the rest.
OdometryIncrement incrementBetween(const Pose2D& from, const Pose2D& to);

}  // namespace rescue_slam
