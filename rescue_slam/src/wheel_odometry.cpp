#include "rescue_slam/wheel_odometry.h"

#include <cmath>

namespace rescue_slam {

void WheelOdometry::imuYaw(double stamp, double yaw) {
  if (!std::isfinite(yaw) || !std::isfinite(stamp)) return;
  if (!yaws_.empty() && stamp <= yaws_.back().first) return;  // out of order
  // Unwrap so that interpolation between samples across +-pi is right.
  const double y = yaws_.empty() ? yaw : yaws_.back().second + wrapAngle(yaw - yaws_.back().second);
  yaws_.emplace_back(stamp, y);
  while (yaws_.size() > 2 && yaws_.front().first < stamp - 1.0) yaws_.pop_front();
}

double WheelOdometry::latestImuStamp() const { return yaws_.empty() ? -INFINITY : yaws_.back().first; }

bool WheelOdometry::yawAt(double stamp, double* yaw) const {
  if (yaws_.empty()) return false;
  if (stamp <= yaws_.front().first) {
    *yaw = yaws_.front().second;
    return yaws_.front().first - stamp <= options_.imu_timeout;
  }
  if (stamp >= yaws_.back().first) {
    *yaw = yaws_.back().second;
    return stamp - yaws_.back().first <= options_.imu_timeout;
  }
  for (size_t k = 1; k < yaws_.size(); ++k) {
    if (yaws_[k].first < stamp) continue;
    const auto& a = yaws_[k - 1];
    const auto& b = yaws_[k];
    const double f = (stamp - a.first) / (b.first - a.first);
    *yaw = a.second + f * (b.second - a.second);
    return b.first - a.first <= 2.0 * options_.imu_timeout;
  }
  return false;
}

WheelOdometry::Result WheelOdometry::encoders(double stamp, const std::array<int32_t, 4>& ticks, double tpm,
                                              WheelIncrement* out) {
  if (!std::isfinite(stamp) || !(tpm > 0.0)) return Result::REJECTED_TIME;
  double yaw = 0.0;
  const bool yaw_fresh = yawAt(stamp, &yaw);
  if (!have_ticks_) {
    have_ticks_ = true;
    last_ticks_ = ticks;
    last_stamp_ = stamp;
    have_yaw_at_last_ = yaw_fresh;
    yaw_at_last_ = yaw;
    return Result::FIRST;
  }
  const double dt = stamp - last_stamp_;
  if (!(dt > 0.0)) return Result::REJECTED_TIME;
  WheelIncrement inc;
  for (int w = 0; w < 4; ++w) {
    // Unsigned difference: correct across the int32 wrap of the MCU's counters.
    const int32_t delta = static_cast<int32_t>(static_cast<uint32_t>(ticks[w]) - static_cast<uint32_t>(last_ticks_[w]));
    inc.wheel_travel[w] = delta / tpm;
    if (std::abs(inc.wheel_travel[w]) > options_.max_wheel_speed * dt) return Result::REJECTED_JUMP;
  }
  last_ticks_ = ticks;
  last_stamp_ = stamp;
  inc.d = 0.25 * (inc.wheel_travel[0] + inc.wheel_travel[1] + inc.wheel_travel[2] + inc.wheel_travel[3]);
  for (int w = 0; w < 4; ++w) inc.wheel_speed[w] = inc.wheel_travel[w] / dt;
  if (slip_) {
    inc.slip = slip_->update(inc.wheel_speed);
    if (inc.slip) {
      // A slipping wheel over-reports: the slowest one is nearest the truth. Its magnitude with the sign of the
      // mean, since the minimum of signed travels misbehaves when reversing or turning on the spot [SPEC A7].
      double slowest = std::abs(inc.wheel_travel[0]);
      for (int w = 1; w < 4; ++w) slowest = std::min(slowest, std::abs(inc.wheel_travel[w]));
      inc.d = inc.d < 0.0 ? -slowest : slowest;
    }
  }
  if (yaw_fresh && have_yaw_at_last_) {
    inc.alpha = wrapAngle(yaw - yaw_at_last_);
    inc.rotation_from_imu = true;
  } else {
    const double left = 0.5 * (inc.wheel_travel[0] + inc.wheel_travel[2]);
    const double right = 0.5 * (inc.wheel_travel[1] + inc.wheel_travel[3]);
    inc.alpha = (right - left) / options_.wheel_base;
  }
  have_yaw_at_last_ = yaw_fresh;
  yaw_at_last_ = yaw;
  MotionNoiseOptions noise = options_.noise;
  if (inc.slip) noise.sigma_d = options_.sigma_d_slip;
  inc.covariance = motionCovariance(inc.d, inc.alpha, noise);
  // Skid steering turns by sliding its wheels: a rotation from their difference is far worse than the IMU's.
  if (!inc.rotation_from_imu) inc.covariance(1, 1) *= options_.wheel_rotation_variance_factor;
  *out = inc;
  return Result::OK;
}

}  // namespace rescue_slam
