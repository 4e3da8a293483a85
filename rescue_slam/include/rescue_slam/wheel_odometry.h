// Slippage-sensitive wheel odometry of the 4-wheel skid-steered Zerg (thesis 3.3): the distance is the mean of the
// four wheels' travel, or, when the slip classifier says the wheels slip, the travel of the slowest wheel with the
// larger slip variance; the rotation is the IMU yaw increment (wheel slip does not affect it). When the IMU is
// missing or stale, the rotation falls back to the wheel difference (d_r - d_l) / B of eq 3.2. ROS-free.
#pragma once

#include <array>
#include <cstdint>
#include <deque>

#include <memory>

#include "rescue_slam/dead_reckoning.h"
#include "rescue_slam/slip_classifier.h"

namespace rescue_slam {

struct WheelOdometryOptions {
  double wheel_base = 0.36;      // m, distance between the left and right wheels (Zerg)
  double imu_timeout = 0.2;      // s: an IMU yaw older than this is stale and the wheels give the rotation
  double max_wheel_speed = 3.0;  // m/s: a larger tick jump between two samples is a corrupt frame and is rejected
  double wheel_rotation_variance_factor = 25.0;  // variance of a wheel-derived rotation relative to eq 3.5's IMU one
  MotionNoiseOptions noise;                      // sigma_d 0.816 cm/m on normal ground (thesis 3.3)
  double sigma_d_slip = 0.2472;                  // m/sqrt(m): distance noise while slipping (thesis 3.3, 24.72 cm/m)
};

struct WheelIncrement {
  double d = 0.0;      // m
  double alpha = 0.0;  // rad
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  double wheel_travel[4] = {0, 0, 0, 0};  // m per wheel over the increment (LF, RF, LR, RR)
  bool rotation_from_imu = false;
  bool slip = false;                    // the classifier's (filtered) decision for this increment
  std::array<double, 4> wheel_speed{};  // m/s per wheel over the increment
};

class WheelOdometry {
 public:
  enum class Result { OK, FIRST, REJECTED_TIME, REJECTED_JUMP };

  explicit WheelOdometry(const WheelOdometryOptions& options = WheelOdometryOptions()) : options_(options) {}

  // Feed the absolute IMU yaw (rad) with its time stamp (s). The last second is kept, so that an encoder sample is
  // paired with the yaw at its own stamp even when the two streams arrive out of step.
  void imuYaw(double stamp, double yaw);
  // Stamp of the newest IMU yaw (s), or -inf.
  double latestImuStamp() const;
  // The IMU yaw at stamp (rad, unwrapped), interpolated; false if no IMU sample lies within imu_timeout of it.
  bool yawAt(double stamp, double* yaw) const;
  // Feed one encoder sample; on OK, *out holds the increment since the previous accepted sample.
  Result encoders(double stamp, const std::array<int32_t, 4>& ticks, double ticks_per_meter, WheelIncrement* out);

  const WheelOdometryOptions& options() const { return options_; }
  // With a classifier the odometry is slip-sensitive; without (default) it always uses the mean wheel travel.
  void setSlipClassifier(std::shared_ptr<SlipClassifier> classifier) { slip_ = std::move(classifier); }

 private:
  WheelOdometryOptions options_;
  std::shared_ptr<SlipClassifier> slip_;
  bool have_ticks_ = false;
  std::array<int32_t, 4> last_ticks_{};
  double last_stamp_ = 0.0;
  std::deque<std::pair<double, double>> yaws_;  // (stamp, unwrapped yaw)
  bool have_yaw_at_last_ = false;
  double yaw_at_last_ = 0.0;
};

}  // namespace rescue_slam
