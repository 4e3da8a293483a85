// Thin ROS wrapper of WheelOdometry: rescue_msgs/WheelEncoders + sensor_msgs/Imu in, rescue_msgs/Displacement2D out.
#include <deque>
#include <memory>
#include <mutex>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <tf2/utils.h>

#include <rescue_msgs/Displacement2D.h>
#include <rescue_msgs/SlipState.h>
#include <rescue_msgs/WheelEncoders.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_parameters.h"
#include "imu_heading.h"
#include "rescue_slam/node_options.h"
#include "rescue_slam/wheel_odometry.h"

namespace rescue_slam {

using rescue_common::prefixedFrame;
using rescue_common::tfPrefix;

class WheelOdometryNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const WheelOdometryNodeOptions options = rescue_common::loadParameters(pnh, wheelOdometryParameters());
    odometry_.reset(new WheelOdometry(options.odometry));
    heading_.reset(new ImuHeading(options.heading_filter, options.heading));
    // Slip-sensitive when a model is given (zerg.launch passes config/slip_tree.yaml); a broken model is an error
    // the user must see, and the odometry then runs without slip detection rather than not at all.
    const std::string& model = options.slip_model;
    const SlipClassifierOptions& so = options.slip;
    if (!model.empty()) {
      try {
        odometry_->setSlipClassifier(std::make_shared<SlipClassifier>(DecisionTree::loadYaml(model), so));
        slip_enabled_ = true;
        NODELET_INFO("wheel_odometry: slip detection with %s", model.c_str());
      } catch (const std::exception& e) {
        NODELET_ERROR("wheel_odometry: cannot load the slip model (%s); running without slip detection", e.what());
        slip_model_error_ = e.what();
      }
    }
    slip_pub_ = nh.advertise<rescue_msgs::SlipState>("slip_state", 50);
    const std::string prefix = tfPrefix(pnh, nh.getNamespace());
    agent_ = prefix;
    base_frame_ = prefixedFrame(prefix, "base_link");
    pub_ = nh.advertise<rescue_msgs::Displacement2D>("displacement", 100);
    imu_sub_ = nh.subscribe("imu/data", 200, &WheelOdometryNodelet::onImu, this);
    enc_sub_ = nh.subscribe("wheel_encoders", 100, &WheelOdometryNodelet::onEncoders, this);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(prefix.empty() ? "wheel_odometry" : prefix);
    diagnostics_->add("wheel odometry", this, &WheelOdometryNodelet::diagnose);
    timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
  }

 private:
  void onImu(const sensor_msgs::Imu::ConstPtr& m) {
    const tf2::Quaternion q(m->orientation.x, m->orientation.y, m->orientation.z, m->orientation.w);
    if (!std::isfinite(q.length2()) || std::abs(q.length2() - 1.0) > 1e-3) {
      std::lock_guard<std::mutex> l(mutex_);
      ++bad_imu_;
      NODELET_WARN_THROTTLE(5.0, "wheel_odometry: dropped an IMU message with an invalid orientation");
      return;
    }
    std::lock_guard<std::mutex> l(mutex_);
    odometry_->imuYaw(m->header.stamp.toSec(), heading_->yaw(*m));
    drain(false);
  }

  // Encoder samples wait until the IMU has caught up with their stamp (the two topics arrive out of step under load);
  // after pending_limit samples (IMU gone) they are processed anyway and the rotation falls back to the wheels.
  void onEncoders(const rescue_msgs::WheelEncoders::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    pending_.push_back(m);
    drain(pending_.size() > pending_limit_);
  }

  void drain(bool force) {
    while (!pending_.empty() && (force || odometry_->latestImuStamp() >= pending_.front()->header.stamp.toSec())) {
      process(pending_.front());
      pending_.pop_front();
      force = force && pending_.size() > pending_limit_;
    }
  }

  void process(const rescue_msgs::WheelEncoders::ConstPtr& m) {
    std::array<int32_t, 4> ticks{m->ticks[0], m->ticks[1], m->ticks[2], m->ticks[3]};
    WheelIncrement inc;
    const WheelOdometry::Result r = odometry_->encoders(m->header.stamp.toSec(), ticks, m->ticks_per_meter, &inc);
    if (r == WheelOdometry::Result::REJECTED_TIME) {
      ++rejected_time_;
      NODELET_WARN_THROTTLE(5.0, "wheel_odometry: dropped an encoder sample with a bad stamp or resolution");
      return;
    }
    if (r == WheelOdometry::Result::REJECTED_JUMP) {
      ++rejected_jump_;
      NODELET_WARN_THROTTLE(5.0, "wheel_odometry: dropped an encoder sample whose ticks jumped beyond %.1f m/s",
                            odometry_->options().max_wheel_speed);
      return;
    }
    if (r != WheelOdometry::Result::OK) return;
    ++accepted_;
    if (!inc.rotation_from_imu) ++without_imu_;
    rescue_msgs::Displacement2DPtr d(new rescue_msgs::Displacement2D);
    d->header.stamp = m->header.stamp;
    d->header.frame_id = base_frame_;
    d->agent = agent_;
    d->d = inc.d;
    d->alpha = inc.alpha;
    d->absolute_heading = false;
    for (int i = 0; i < 4; ++i) d->covariance[i] = inc.covariance(i / 2, i % 2);
    pub_.publish(d);
    if (slip_enabled_) {
      if (inc.slip) ++slip_increments_;
      rescue_msgs::SlipStatePtr st(new rescue_msgs::SlipState);
      st->header = d->header;
      st->slip = inc.slip;
      const auto diff = wheelSpeedDifferences(inc.wheel_speed);
      for (int i = 0; i < 4; ++i) st->wheel_speed_differences[i] = static_cast<float>(diff[i]);
      slip_pub_.publish(st);
    }
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> l(mutex_);
    if (accepted_ == 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no encoder data yet");
    else if (without_imu_ > 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "IMU missing: rotation from wheels");
    else if (rejected_jump_ + rejected_time_ + bad_imu_ > 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "bad samples dropped");
    else if (!slip_model_error_.empty())
      s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "slip model not loaded: " + slip_model_error_);
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
    s.add("slip detection", slip_enabled_ ? "on" : "off");
    s.add("increments classified as slip", slip_increments_);
    s.add("increments", accepted_);
    s.add("increments without IMU", without_imu_);
    s.add("dropped: bad stamp", rejected_time_);
    s.add("dropped: tick jump", rejected_jump_);
    s.add("dropped: bad IMU", bad_imu_);
    heading_->diagnose(s);
  }

  std::unique_ptr<WheelOdometry> odometry_;
  std::unique_ptr<ImuHeading> heading_;
  bool slip_enabled_ = false;
  std::string slip_model_error_;
  unsigned long slip_increments_ = 0;
  ros::Publisher slip_pub_;
  std::deque<rescue_msgs::WheelEncoders::ConstPtr> pending_;
  size_t pending_limit_ = 10;  // encoder samples (0.5 s at 20 Hz) to wait for the IMU
  std::string agent_, base_frame_;
  std::mutex mutex_;
  unsigned long accepted_ = 0, without_imu_ = 0, rejected_time_ = 0, rejected_jump_ = 0, bad_imu_ = 0;
  ros::Publisher pub_;
  ros::Subscriber imu_sub_, enc_sub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer timer_;
};

}  // namespace rescue_slam

PLUGINLIB_EXPORT_CLASS(rescue_slam::WheelOdometryNodelet, nodelet::Nodelet)
