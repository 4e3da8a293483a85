// Thin ROS wrapper of VisualOdometry (Lurker): side-camera images on "camera_side/image_raw" and the IMU yaw on
// "imu/data" in; rescue_msgs/VisualOdometry on "visual_odometry" and rescue_msgs/Displacement2D on "displacement"
// (for dead reckoning and the RFID edge estimator) out.
#include <cmath>
#include <deque>
#include <memory>
#include <mutex>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <opencv2/imgproc.hpp>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <tf2/utils.h>

#include <rescue_msgs/Displacement2D.h>
#include <rescue_msgs/VisualOdometry.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_pace.h"
#include "rescue_common/ros_parameters.h"
#include "imu_heading.h"
#include "rescue_slam/node_options.h"
#include "rescue_slam/visual_odometry.h"

namespace rescue_slam {

using rescue_common::prefixedFrame;
using rescue_common::tfPrefix;

class VisualOdometryNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const VisualOdometryNodeOptions options = rescue_common::loadParameters(pnh, visualOdometryParameters());
    heading_.reset(new ImuHeading(options.heading_filter, options.heading));
    const VisualOdometryOptions& o = options.vo;
    speed_ = options.translational_speed;
    imu_timeout_ = options.imu_timeout;
    options_ = o;
    const std::string& model = options.model;
    agent_ = tfPrefix(pnh, nh.getNamespace());
    base_frame_ = prefixedFrame(agent_, "base_link");
    try {
      vo_.reset(new VisualOdometry(TileCodingClassifier::load(model), o));
    } catch (const std::exception& e) {
      // Without its classifier the VO cannot tell forward from backward: say so loudly and publish nothing.
      model_error_ = e.what();
      NODELET_ERROR("visual_odometry: cannot load the motion classifier (%s); no visual odometry", e.what());
    }
    vo_pub_ = nh.advertise<rescue_msgs::VisualOdometry>("visual_odometry", 20);
    disp_pub_ = nh.advertise<rescue_msgs::Displacement2D>("displacement", 50);
    imu_sub_ = nh.subscribe("imu/data", 200, &VisualOdometryNodelet::onImu, this);
    image_sub_ = nh.subscribe("camera_side/image_raw", 5, &VisualOdometryNodelet::onImage, this);
    pace_.init(nh, getName(), image_sub_);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(agent_.empty() ? "visual_odometry" : agent_);
    diagnostics_->add("visual odometry", this, &VisualOdometryNodelet::diagnose);
    timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
  }

 private:
  void onImu(const sensor_msgs::Imu::ConstPtr& m) {
    const tf2::Quaternion q(m->orientation.x, m->orientation.y, m->orientation.z, m->orientation.w);
    std::lock_guard<std::mutex> l(mutex_);
    if (!std::isfinite(q.length2()) || std::abs(q.length2() - 1.0) > 1e-3) {
      ++bad_imu_;
      return;
    }
    const double t = m->header.stamp.toSec();
    if (!yaws_.empty() && t < yaws_.back().first) return;  // out of order
    yaws_.emplace_back(t, heading_->yaw(*m));
    while (yaws_.size() > 2 && t - yaws_.front().first > 2.0) yaws_.pop_front();
    drain(false);
  }

  // Images wait for the IMU to reach their stamp (the IMU may come through a slower driver than the camera), so
  // that each is paired with the yaw of its own time whatever the delays; one that waited longer than
  // kMaxImuWait (stamps) goes on with what there is.
  void onImage(const sensor_msgs::Image::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!pending_.empty() && m->header.stamp <= pending_.back()->header.stamp) {
      ++bad_images_;
      pace_.processed(m->header.stamp);
      return;
    }
    pending_.push_back(m);
    drain(false);
  }

  void drain(bool all) {
    static constexpr double kMaxImuWait = 0.3;  // s
    while (!pending_.empty()) {
      const sensor_msgs::Image::ConstPtr m = pending_.front();
      const double t = m->header.stamp.toSec();
      const bool imu_there = !yaws_.empty() && yaws_.back().first >= t;
      const bool waited = pending_.back()->header.stamp.toSec() - t > kMaxImuWait;
      if (!all && !imu_there && !waited) return;
      pending_.pop_front();
      handleImage(m);
      pace_.processed(m->header.stamp);
    }
  }

  // The IMU yaw at t: the newest sample not after it, if within imu_timeout; NaN otherwise.
  double yawAt(double t) const {
    for (auto it = yaws_.rbegin(); it != yaws_.rend(); ++it)
      if (it->first <= t + 1e-9) return t - it->first < imu_timeout_ ? it->second : NAN;
    return NAN;
  }

  void handleImage(const sensor_msgs::Image::ConstPtr& m) {
    if (!vo_) return;
    cv::Mat grey;
    const bool size_ok = m->height > 0 && m->width > 0 && m->data.size() >= static_cast<size_t>(m->step) * m->height;
    if (size_ok && m->encoding == "mono8") {
      grey = cv::Mat(m->height, m->width, CV_8UC1, const_cast<uint8_t*>(m->data.data()), m->step).clone();
    } else if (size_ok && (m->encoding == "bgr8" || m->encoding == "rgb8")) {
      const cv::Mat colour(m->height, m->width, CV_8UC3, const_cast<uint8_t*>(m->data.data()), m->step);
      cv::cvtColor(colour, grey, m->encoding == "bgr8" ? cv::COLOR_BGR2GRAY : cv::COLOR_RGB2GRAY);
    } else {
      ++bad_images_;
      NODELET_WARN_THROTTLE(5.0, "visual_odometry: dropped an image (encoding '%s', %ux%u, %zu bytes)",
                            m->encoding.c_str(), m->width, m->height, m->data.size());
      return;
    }
    if (have_stamp_ && m->header.stamp <= last_stamp_) {
      ++bad_images_;
      return;
    }
    have_stamp_ = true;
    last_stamp_ = m->header.stamp;
    const double yaw = yawAt(m->header.stamp.toSec());
    if (std::isnan(yaw)) ++without_imu_;
    const VisualOdometryFrame r = vo_->update(grey, m->header.stamp.toSec(), speed_, yaw);
    ++frames_;
    ++motion_counts_[static_cast<int>(r.motion)];
    last_tracks_ = r.trackings;

    rescue_msgs::VisualOdometryPtr v(new rescue_msgs::VisualOdometry);
    v->header.stamp = m->header.stamp;
    v->header.frame_id = base_frame_;
    v->motion = r.motion == Motion::FORWARD    ? rescue_msgs::VisualOdometry::FORWARD
                : r.motion == Motion::BACKWARD ? rescue_msgs::VisualOdometry::BACKWARD
                                               : rescue_msgs::VisualOdometry::NONE;
    std::array<double, 3> votes = r.votes;
    const double total = votes[0] + votes[1] + votes[2];
    std::sort(votes.begin(), votes.end());
    v->vote_margin = total > 0 ? static_cast<float>((votes[2] - votes[1]) / total) : 0.0f;
    v->d = r.d;
    v->n_tracks = static_cast<uint16_t>(std::min(r.trackings, 65535));
    vo_pub_.publish(v);

    rescue_msgs::Displacement2DPtr d(new rescue_msgs::Displacement2D);
    d->header = v->header;
    d->agent = agent_;
    d->d = r.d;
    d->alpha = r.alpha;
    d->absolute_heading = false;
    // The VO's own noise model: sigma_d per sqrt(m) for the distance, the IMU's for the turn.
    Eigen::Matrix2d cov = motionCovariance(r.d, r.alpha, options_.noise);
    cov(0, 0) = std::abs(r.d) * options_.sigma_d * options_.sigma_d;
    for (int i = 0; i < 4; ++i) d->covariance[i] = cov(i / 2, i % 2);
    disp_pub_.publish(d);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!model_error_.empty())
      s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no classifier: " + model_error_);
    else if (frames_ == 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no image yet");
    else if (last_tracks_ == 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no features tracked (blank or dark image?)");
    else if (without_imu_ > 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "frames without a fresh IMU yaw");
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "tracking");
    s.add("frames", frames_);
    s.add("frames forward", motion_counts_[1]);
    s.add("frames backward", motion_counts_[2]);
    s.add("frames none", motion_counts_[0]);
    s.add("trackings in the last frame", last_tracks_);
    s.add("dropped images", bad_images_);
    s.add("frames without IMU yaw", without_imu_);
    s.add("dropped IMU messages", bad_imu_);
    heading_->diagnose(s);
  }

  std::unique_ptr<VisualOdometry> vo_;
  std::unique_ptr<ImuHeading> heading_;
  VisualOdometryOptions options_;
  std::string model_error_, agent_, base_frame_;
  double speed_ = 0.25;                               // m/s, v_T: the Lurker's relay speed
  double imu_timeout_ = 0.2;                          // s
  std::deque<std::pair<double, double>> yaws_;        // (s, rad): the IMU yaw of the last two seconds
  std::deque<sensor_msgs::Image::ConstPtr> pending_;  // images waiting for the IMU to reach their stamp
  ros::Time last_stamp_;
  bool have_stamp_ = false;
  std::mutex mutex_;
  unsigned long frames_ = 0, bad_images_ = 0, without_imu_ = 0, bad_imu_ = 0, motion_counts_[3] = {0, 0, 0};
  int last_tracks_ = 0;
  ros::Publisher vo_pub_, disp_pub_;
  ros::Subscriber imu_sub_, image_sub_;
  rescue_common::PaceReporter pace_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer timer_;
};

}  // namespace rescue_slam

PLUGINLIB_EXPORT_CLASS(rescue_slam::VisualOdometryNodelet, nodelet::Nodelet)
