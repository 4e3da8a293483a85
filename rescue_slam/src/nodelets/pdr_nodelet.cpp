// Thin ROS wrapper of PedestrianDeadReckoning: sensor_msgs/Imu (body-worn) in, one rescue_msgs/Displacement2D with
// absolute heading per detected step out (integrated by the DeadReckoning nodelet).
#include <cmath>
#include <memory>
#include <mutex>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <tf2/utils.h>

#include <rescue_msgs/Displacement2D.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_pace.h"
#include "rescue_common/ros_parameters.h"
#include "imu_heading.h"
#include "rescue_slam/node_options.h"
#include "rescue_slam/pedestrian_dead_reckoning.h"

namespace rescue_slam {

using rescue_common::prefixedFrame;
using rescue_common::tfPrefix;

class PdrNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const PdrNodeOptions options = rescue_common::loadParameters(pnh, pdrParameters());
    imu_timeout_ = options.imu_timeout;
    pdr_.reset(new PedestrianDeadReckoning(options.pdr));
    heading_.reset(new ImuHeading(options.heading_filter, options.heading));
    const std::string prefix = tfPrefix(pnh, nh.getNamespace());
    agent_ = prefix;
    base_frame_ = prefixedFrame(prefix, "base_link");
    pub_ = nh.advertise<rescue_msgs::Displacement2D>("displacement", 50);
    sub_ = nh.subscribe("imu/data", 500, &PdrNodelet::onImu, this);
    pace_.init(nh, getName(), sub_);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(prefix.empty() ? "pdr" : prefix);
    diagnostics_->add("pedestrian dead reckoning", this, &PdrNodelet::diagnose);
    timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
  }

 private:
  void onImu(const sensor_msgs::Imu::ConstPtr& m) {
    handleImu(m);
    pace_.processed(m->header.stamp);
  }

  void handleImu(const sensor_msgs::Imu::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    const double t = m->header.stamp.toSec();
    const auto& a = m->linear_acceleration;
    const tf2::Quaternion q(m->orientation.x, m->orientation.y, m->orientation.z, m->orientation.w);
    if (!std::isfinite(a.x + a.y + a.z) || !std::isfinite(q.length2()) || std::abs(q.length2() - 1.0) > 1e-3) {
      ++bad_;
      NODELET_WARN_THROTTLE(5.0, "pdr: dropped an IMU message with non-finite acceleration or invalid orientation");
      return;
    }
    if (last_t_ > 0 && t <= last_t_) {
      ++out_of_order_;
      NODELET_WARN_THROTTLE(5.0, "pdr: dropped an IMU message that is not newer than the last one");
      return;
    }
    if (last_t_ > 0 && t - last_t_ > imu_timeout_) {
      ++gaps_;
      NODELET_WARN_THROTTLE(5.0, "pdr: the IMU was silent for %.2f s; steps in the gap are lost", t - last_t_);
    }
    last_t_ = t;
    PdrStep step;
    if (first_t_ < 0) first_t_ = t;
    if (!pdr_->add(t, a.x, a.y, a.z, heading_->yaw(*m), &step)) return;
    double start_heading = 0.0;
    if (steps_ == 0 && heading_->startHeading(&start_heading)) {
      // Before the first step, a step of length zero with the heading the wearer had at the start: the dead
      // reckoning aligns its odom frame's x axis with its first message's heading, and the station places that frame
      // by the agent's start pose. The first step's own heading would rotate the whole track by whatever the wearer
      // turned before it (7 degrees, 2.8 m of ATE, in a demo run).
      rescue_msgs::Displacement2DPtr d0(new rescue_msgs::Displacement2D);
      d0->header.stamp = ros::Time(first_t_);
      d0->header.frame_id = base_frame_;
      d0->agent = agent_;
      d0->d = 0.0;
      d0->alpha = start_heading;
      d0->absolute_heading = true;
      d0->covariance[0] = 1e-12;
      d0->covariance[3] = step.covariance(1, 1);
      pub_.publish(d0);
    }
    ++steps_;
    rescue_msgs::Displacement2DPtr d(new rescue_msgs::Displacement2D);
    d->header.stamp = ros::Time(step.stamp);
    d->header.frame_id = base_frame_;
    d->agent = agent_;
    d->d = step.d;
    d->alpha = step.heading;
    d->absolute_heading = true;
    for (int i = 0; i < 4; ++i) d->covariance[i] = step.covariance(i / 2, i % 2);
    pub_.publish(d);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> l(mutex_);
    if (last_t_ <= 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no IMU data yet");
    else if (bad_ + out_of_order_ + gaps_ > 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "bad or missing IMU data");
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, pdr_->detector().standing() ? "standing" : "walking");
    s.add("steps", steps_);
    s.add("step length (m)", pdr_->stepLength());
    s.add("step frequency (Hz)", pdr_->detector().stepFrequency());
    s.add("dropped: bad", bad_);
    s.add("dropped: out of order", out_of_order_);
    s.add("IMU gaps", gaps_);
    heading_->diagnose(s);
  }

  std::unique_ptr<PedestrianDeadReckoning> pdr_;
  std::unique_ptr<ImuHeading> heading_;
  std::string agent_, base_frame_;
  rescue_common::PaceReporter pace_;
  double imu_timeout_ = 0.5;  // s without IMU data that counts as a gap
  std::mutex mutex_;
  double last_t_ = 0.0;
  double first_t_ = -1.0;  // s, stamp of the first IMU message
  unsigned long steps_ = 0, bad_ = 0, out_of_order_ = 0, gaps_ = 0;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer timer_;
};

}  // namespace rescue_slam

PLUGINLIB_EXPORT_CLASS(rescue_slam::PdrNodelet, nodelet::Nodelet)
