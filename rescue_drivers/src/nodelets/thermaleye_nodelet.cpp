// ThermalEye 3600AS driver (rescue_drivers/thermal_camera.h): frames from a V4L2 frame grabber, or a video file or
// image sequence for replay (~source), brought to the sensor's 160x120 mono8 (grey proportional to temperature) and
// published with image_transport as "camera_thermal/image_raw" + "camera_thermal/camera_info". The camera model
// comes from a calibration file (~calibration_file, camera_calibration_parsers: YAML or INI, e.g. from the
// chessboard calibration of SPEC 2.3.1); without one, a nominal pinhole from the datasheet's field of view, with a
// warning. Empty and uniform ("no signal") frames are dropped and counted; a source that stops delivering or
// disappears is reopened with back-off; a file source loops (~loop) or stops at its end.
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <thread>

#include <camera_calibration_parsers/parse.h>
#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <opencv2/core/utils/logger.hpp>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>

#include "rescue_drivers/backoff.h"
#include "rescue_drivers/thermal_camera.h"
#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_drivers/node_options.h"

namespace rescue_drivers {

struct ThermalEyeOptions {
  std::string source = "/dev/video0";  // V4L2 device, video file or image pattern (thermal::parseSource)
  std::string calibration_file;        // camera_calibration_parsers file; empty: nominal from the field of view
  std::string camera_name = "thermaleye";
  std::string frame_id = "camera_thermal";  // prefixed with the agent's namespace
  thermal::CaptureOptions capture;          // grab_width, grab_height, fps (V4L2 only)
  thermal::ImageOptions image;              // width, height (sensor), min_spread
  double replay_rate = 30.0;                // Hz at which a file source is played (a device paces itself)
  bool loop = true;                         // a file source starts again at its end
  double latency = 0.033;                   // s from exposure to the host (analog signal + grabber: about one frame)
  double frame_timeout = 1.0;               // s without a good frame before a device counts as gone
  double hfov_deg = 50.0, vfov_deg = 37.0;  // datasheet field of view, for the nominal model
};

class ThermalEyeNodelet : public nodelet::Nodelet {
 public:
  ~ThermalEyeNodelet() override {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const ThermalEyeNodeOptions n = rescue_common::loadParameters(pnh, thermalEyeParameters());
    ThermalEyeOptions& o = o_;
    o.source = n.source;
    o.calibration_file = n.calibration_file;
    o.camera_name = n.camera_name;
    o.frame_id = n.frame_id;
    o.capture.grab_width = n.grab_width;
    o.capture.grab_height = n.grab_height;
    o.capture.fps = n.fps;
    o.image.width = n.width;
    o.image.height = n.height;
    o.image.min_spread = n.min_spread;
    o.replay_rate = n.replay_rate;
    o.loop = n.loop;
    o.latency = n.latency;
    o.frame_timeout = n.frame_timeout;
    o.hfov_deg = n.hfov_deg;
    o.vfov_deg = n.vfov_deg;
    backoff_.set(n.reconnect_min, n.reconnect_max);
    if (o.image.width < 2 || o.image.height < 2) {
      NODELET_ERROR("thermaleye: ~width x ~height %d x %d is not an image size; using 160 x 120", o.image.width,
                    o.image.height);
      o.image.width = 160, o.image.height = 120;
    }
    source_ = thermal::parseSource(o.source);
    // OpenCV warns on every read past the last image of a sequence, i.e. at every loop; its warnings are
    // process-wide, so they are silenced only when such a replay is configured.
    if (source_.kind == thermal::Source::IMAGE_SEQUENCE)
      cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
    frame_ = rescue_common::prefixedFrame(rescue_common::tfPrefix(pnh, nh.getNamespace()), o.frame_id);
    loadCameraInfo();
    ros::NodeHandle camera_nh(nh, "camera_thermal");
    it_.reset(new image_transport::ImageTransport(camera_nh));
    pub_ = it_->advertiseCamera("image_raw", 10);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID("thermaleye " + o.source);
    diagnostics_->add("camera", this, &ThermalEyeNodelet::diagnose);
    diag_timer_ =
        nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    running_ = true;
    thread_ = std::thread(&ThermalEyeNodelet::run, this);
  }

 private:
  using Clock = std::chrono::steady_clock;

  void loadCameraInfo() {
    std::string name;
    if (!o_.calibration_file.empty() && camera_calibration_parsers::readCalibration(o_.calibration_file, name, info_)) {
      if (static_cast<int>(info_.width) != o_.image.width || static_cast<int>(info_.height) != o_.image.height)
        NODELET_WARN("thermaleye: %s is a calibration of %ux%u images, the driver publishes %dx%d",
                     o_.calibration_file.c_str(), info_.width, info_.height, o_.image.width, o_.image.height);
      calibration_ = o_.calibration_file;
      return;
    }
    if (!o_.calibration_file.empty())
      NODELET_WARN("thermaleye: cannot read the calibration %s; using the nominal model from the field of view",
                   o_.calibration_file.c_str());
    else
      NODELET_WARN("thermaleye: no ~calibration_file; using the nominal model from the %.0f x %.0f deg field of view",
                   o_.hfov_deg, o_.vfov_deg);
    double fx, fy, cx, cy;
    thermal::nominalIntrinsics(o_.image.width, o_.image.height, o_.hfov_deg, o_.vfov_deg, &fx, &fy, &cx, &cy);
    info_ = sensor_msgs::CameraInfo();
    info_.width = o_.image.width, info_.height = o_.image.height;
    info_.distortion_model = "plumb_bob";
    info_.D = {0, 0, 0, 0, 0};
    info_.K = {fx, 0, cx, 0, fy, cy, 0, 0, 1};
    info_.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    info_.P = {fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0};
    calibration_ = "nominal (field of view)";
  }

  bool isFile() const { return source_.kind != thermal::Source::DEVICE; }

  void run() {
    cv::Mat grab, mono;
    auto next_frame = Clock::now();
    while (running_ && ros::ok()) {
      if (!open_) {
        std::string err;
        if (thermal::open(source_, o_.capture, &capture_, &err)) {
          std::lock_guard<std::mutex> l(mutex_);
          open_ = true;
          ++opens_;
          last_good_ = Clock::now();
          backoff_.reset();
          if (looped_)
            NODELET_DEBUG("thermaleye: %s from the start again", o_.source.c_str());
          else
            NODELET_INFO("thermaleye: reading %s (%s)", o_.source.c_str(), isFile() ? "replay" : "V4L2");
          looped_ = false;
        } else {
          note(err);
          NODELET_WARN_THROTTLE(10.0, "thermaleye: %s; retrying in %.1f s", err.c_str(), backoff_.delay());
          backoff_.wait([this] { return running_.load(); });
          continue;
        }
      }
      if (isFile()) {  // a file is played at the replay rate
        std::this_thread::sleep_until(next_frame);
        next_frame = std::max(next_frame + std::chrono::duration_cast<Clock::duration>(
                                               std::chrono::duration<double>(1.0 / std::max(0.1, o_.replay_rate))),
                              Clock::now() - std::chrono::milliseconds(100));
      }
      bool got = false;
      try {
        got = capture_.read(grab);
      } catch (const cv::Exception& e) { note(std::string("OpenCV: ") + e.what()); }
      const ros::Time stamp = ros::Time::now() - ros::Duration(o_.latency);
      if (!got) {
        if (isFile()) {
          if (o_.loop && frames_since_open_ > 0) {
            NODELET_DEBUG("thermaleye: end of %s, starting again", o_.source.c_str());
            reopen("end of the recording");
            looped_ = true;
          } else if (!o_.loop && frames_since_open_ > 0) {
            NODELET_INFO_ONCE("thermaleye: end of %s (~loop is off)", o_.source.c_str());
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
          } else {
            lost("no frame could be read");
          }
        } else if (Clock::now() - last_good_ > std::chrono::duration<double>(o_.frame_timeout)) {
          lost("no frame for " + std::to_string(o_.frame_timeout) + " s");
        } else {
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        continue;
      }
      const thermal::FrameStatus status = thermal::toThermalImage(grab, o_.image, &mono);
      std::lock_guard<std::mutex> l(mutex_);
      ++frames_since_open_;
      if (status != thermal::FrameStatus::OK) {
        ++dropped_[static_cast<int>(status)];
        last_error_ = thermal::describe(status);
        if (!isFile() && Clock::now() - last_good_ > std::chrono::duration<double>(o_.frame_timeout))
          NODELET_WARN_THROTTLE(5.0, "thermaleye: %s for %.1f s", last_error_.c_str(), o_.frame_timeout);
        continue;
      }
      last_good_ = Clock::now();
      ++published_;
      std_msgs::Header h;
      h.stamp = stamp;
      h.frame_id = frame_;
      sensor_msgs::ImagePtr img = cv_bridge::CvImage(h, "mono8", mono).toImageMsg();
      sensor_msgs::CameraInfoPtr info(new sensor_msgs::CameraInfo(info_));
      info->header = h;
      pub_.publish(img, info);
    }
  }

  void note(const std::string& e) {
    std::lock_guard<std::mutex> l(mutex_);
    last_error_ = e;
  }

  void reopen(const std::string& why) {
    capture_.release();
    std::lock_guard<std::mutex> l(mutex_);
    open_ = false;
    frames_since_open_ = 0;
    if (why != "end of the recording") last_error_ = why;
  }

  void lost(const std::string& why) {
    NODELET_WARN("thermaleye: %s: %s; reopening", o_.source.c_str(), why.c_str());
    reopen(why);
    {
      std::lock_guard<std::mutex> l(mutex_);
      ++losses_;
    }
    backoff_.wait([this] { return running_.load(); });
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> l(mutex_);
    using S = diagnostic_msgs::DiagnosticStatus;
    const unsigned long dropped = dropped_[1] + dropped_[2] + dropped_[3];
    if (!open_)
      st.summary(S::ERROR, "source not open: " + last_error_);
    else if (!isFile() && Clock::now() - last_good_ > std::chrono::duration<double>(o_.frame_timeout))
      st.summary(S::ERROR, "no image: " + last_error_);
    else if (dropped > 0)
      st.summary(S::WARN, "streaming; bad frames dropped");
    else
      st.summary(S::OK, "streaming");
    st.add("source", o_.source);
    st.add("calibration", calibration_);
    st.add("images published", published_);
    st.add("frames dropped: empty", dropped_[static_cast<int>(thermal::FrameStatus::EMPTY)]);
    st.add("frames dropped: no signal", dropped_[static_cast<int>(thermal::FrameStatus::NO_SIGNAL)]);
    st.add("frames dropped: unsupported format", dropped_[static_cast<int>(thermal::FrameStatus::UNSUPPORTED)]);
    st.add("source opened", opens_);
    st.add("source lost", losses_);
    st.add("last error", last_error_);
  }

  ThermalEyeOptions o_;
  thermal::Source source_;
  std::string frame_, calibration_, last_error_;
  sensor_msgs::CameraInfo info_;
  Backoff backoff_;
  cv::VideoCapture capture_;
  std::atomic<bool> running_{false};
  bool open_ = false, looped_ = false;
  Clock::time_point last_good_;
  unsigned long published_ = 0, opens_ = 0, losses_ = 0, frames_since_open_ = 0, dropped_[4] = {0, 0, 0, 0};
  std::mutex mutex_;
  std::thread thread_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::CameraPublisher pub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer diag_timer_;
};

}  // namespace rescue_drivers

PLUGINLIB_EXPORT_CLASS(rescue_drivers::ThermalEyeNodelet, nodelet::Nodelet)
