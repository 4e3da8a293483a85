// Xsens MTi/MTx/MTi-600 driver (Xbus; rescue_drivers/xbus.h): GoToConfig, then for newer devices
// (~message_format mtdata2) the MTData2 output configuration (orientation quaternion, calibrated acceleration, rate
// of turn, magnetic field, packet counter, sample time at ~rate), or for the thesis's MTi/MTx (mtdata_quaternion,
// mtdata_euler) the legacy output mode (calibrated data + orientation), settings (sample counter, orientation form)
// and sampling period, an optional filter profile (~filter_profile: the device's scenario id, e.g. one with magnetic-disturbance
// adaptation, AMD, indoors), GoToMeasurement; then MTData2 messages as sensor_msgs/Imu on "imu/data" (orientation
// covariance from the datasheet: roll/pitch 0.5 deg, yaw 1 deg) and sensor_msgs/MagneticField on "imu/mag". Frames
// with a bad checksum are dropped and counted; a device that stops sending or disappears is reopened with back-off.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/MagneticField.h>

#include "rescue_drivers/backoff.h"
#include "rescue_drivers/clock_sync.h"
#include "rescue_drivers/serial_port.h"
#include "rescue_drivers/xbus.h"
#include "rescue_common/ros_frames.h"

namespace rescue_drivers {

class XsensNodelet : public nodelet::Nodelet {
 public:
  ~XsensNodelet() override {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param("port", port_, port_);
    pnh.param("baud", baud_, baud_);
    pnh.param("rate", rate_, rate_);
    pnh.param("filter_profile", filter_profile_, filter_profile_);
    pnh.param("message_format", format_, format_);
    if (format_ != "mtdata2" && format_ != "mtdata_quaternion" && format_ != "mtdata_euler") {
      NODELET_ERROR("xsens: ~message_format must be mtdata2, mtdata_quaternion or mtdata_euler, not '%s'; using mtdata2", format_.c_str());
      format_ = "mtdata2";
    }
    legacy_ = format_ != "mtdata2";
    legacy_settings_ = 0x1u | (format_ == "mtdata_euler" ? 0x4u : 0x0u);  // sample counter; orientation form
    pnh.param("data_timeout", data_timeout_, data_timeout_);
    int sync_window = 100;
    bool same_clock = false;
    pnh.param("time_sync_window", sync_window, sync_window);
    pnh.param("device_clock_is_ros_time", same_clock, same_clock);
    sync_ = ClockSync(static_cast<size_t>(std::max(1, sync_window)), 32, 1e-4);
    sync_.setSameClock(same_clock);
    double backoff_min = 0.5, backoff_max = 8.0;
    pnh.param("reconnect_min", backoff_min, backoff_min);
    pnh.param("reconnect_max", backoff_max, backoff_max);
    backoff_.set(backoff_min, backoff_max);
    pnh.param("sigma_roll_pitch_deg", sigma_rp_deg_, sigma_rp_deg_);
    pnh.param("sigma_yaw_deg", sigma_yaw_deg_, sigma_yaw_deg_);
    std::string frame = "imu";
    pnh.param("frame_id", frame, frame);
    frame_ = rescue_common::prefixedFrame(rescue_common::tfPrefix(pnh, nh.getNamespace()), frame);
    imu_pub_ = nh.advertise<sensor_msgs::Imu>("imu/data", 100);
    mag_pub_ = nh.advertise<sensor_msgs::MagneticField>("imu/mag", 100);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID("xsens " + port_);
    diagnostics_->add("device", this, &XsensNodelet::diagnose);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    running_ = true;
    thread_ = std::thread(&XsensNodelet::run, this);
  }

 private:
  bool note(const std::string& e) {
    std::lock_guard<std::mutex> l(mutex_);
    last_error_ = e;
    return false;
  }

  // Sends a message and waits for its acknowledgement (MID + 1); MTData2 arriving meanwhile is skipped.
  bool request(const xbus::Message& m, double timeout_s) {
    const auto bytes = xbus::encode(m);
    std::string err;
    if (!serial_.write(std::string(bytes.begin(), bytes.end()), &err)) return note("write: " + err);
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    char buf[2048];
    while (running_ && std::chrono::steady_clock::now() < until) {
      const int n = serial_.read(buf, sizeof buf, 20, &err);
      if (n < 0) return note("read: " + err);
      parser_.feed(reinterpret_cast<const uint8_t*>(buf), n);
      xbus::Message r;
      while (parser_.next(&r)) {
        if (r.mid == xbus::ERROR) return note("device error " + std::to_string(r.payload.empty() ? 0 : r.payload[0]));
        if (r.mid == static_cast<uint8_t>(m.mid + 1)) return true;
      }
    }
    char mid[8];
    std::snprintf(mid, sizeof mid, "0x%02X", m.mid);
    return note(std::string("no acknowledgement of message ") + mid);
  }

  bool connect() {
    std::string err;
    if (!serial_.open(port_, baud_, &err)) return note(err);
    xbus::Message m;
    m.mid = xbus::GO_TO_CONFIG;
    if (!request(m, 1.0)) return false;
    const uint16_t hz = static_cast<uint16_t>(std::clamp(rate_, 1, 400));
    if (legacy_) {
      xbus::Message mode, settings, period;
      mode.mid = xbus::SET_OUTPUT_MODE;
      mode.payload = {0x00, static_cast<uint8_t>(kLegacyMode)};  // calibrated data + orientation
      settings.mid = xbus::SET_OUTPUT_SETTINGS;
      settings.payload = {0, 0, 0, static_cast<uint8_t>(legacy_settings_)};
      period.mid = xbus::SET_PERIOD;
      const uint16_t ticks = static_cast<uint16_t>(115200 / std::clamp(rate_, 1, 512));
      period.payload = {static_cast<uint8_t>(ticks >> 8), static_cast<uint8_t>(ticks & 0xFF)};
      if (!request(mode, 1.0) || !request(settings, 1.0) || !request(period, 1.0)) return false;
    } else if (!request(xbus::outputConfiguration({{0x1020, 0xFFFF}, {0x1060, 0xFFFF}, {0x2010, hz}, {0x4020, hz}, {0x8020, hz}, {0xC020, hz}}), 1.0)) {
      return false;
    }
    if (filter_profile_ > 0) {
      xbus::Message f;
      f.mid = xbus::SET_FILTER_PROFILE;
      f.payload = {static_cast<uint8_t>(filter_profile_ >> 8), static_cast<uint8_t>(filter_profile_ & 0xFF)};
      if (!request(f, 1.0)) return false;
    }
    m.mid = xbus::GO_TO_MEASUREMENT;
    if (!request(m, 1.0)) return false;
    std::lock_guard<std::mutex> l(mutex_);
    sync_.reset();  // the device's counter may have restarted
    connected_ = true;
    ++connects_;
    return true;
  }

  void run() {
    char buf[4096];
    while (running_ && ros::ok()) {
      if (!connected_) {
        if (connect()) {
          backoff_.reset();
          last_data_ = std::chrono::steady_clock::now();
          NODELET_INFO("xsens: measuring on %s", port_.c_str());
        } else {
          serial_.close();
          NODELET_WARN_THROTTLE(10.0, "xsens: %s: %s; retrying in %.1f s", port_.c_str(), last_error_.c_str(), backoff_.delay());
          backoff_.wait([this] { return running_.load(); });
          continue;
        }
      }
      std::string err;
      const int n = serial_.read(buf, sizeof buf, 50, &err);
      if (n < 0) {
        lost("device gone: " + err);
        continue;
      }
      const ros::Time now = ros::Time::now();
      parser_.feed(reinterpret_cast<const uint8_t*>(buf), n);
      xbus::Message m;
      while (parser_.next(&m)) handle(m, now);
      if (std::chrono::steady_clock::now() - last_data_ > std::chrono::duration<double>(data_timeout_))
        lost("no data for " + std::to_string(data_timeout_) + " s");
    }
  }

  void lost(const std::string& why) {
    NODELET_WARN("xsens: %s: %s; reconnecting", port_.c_str(), why.c_str());
    note(why);
    serial_.close();
    std::lock_guard<std::mutex> l(mutex_);
    connected_ = false;
    ++disconnects_;
  }

  void handle(const xbus::Message& m, const ros::Time& stamp) {
    if (m.mid == xbus::ERROR) {
      std::lock_guard<std::mutex> l(mutex_);
      ++device_errors_;
      return;
    }
    if (m.mid != (legacy_ ? xbus::MT_DATA : xbus::MT_DATA2)) return;
    if (stamp.isZero()) {  // simulated time not running yet: no stamp can be given (nor a sync sample taken)
      std::lock_guard<std::mutex> l(mutex_);
      ++no_clock_;
      return;
    }
    xbus::Sample s;
    std::string err;
    const bool decoded = legacy_ ? xbus::decodeMtData(m.payload, kLegacyMode, legacy_settings_, &s, &err)
                                 : xbus::decodeMtData2(m.payload, &s, &err);
    std::array<double, 4> q;
    if (!decoded || !xbus::orientation(s, &q)) {
      std::lock_guard<std::mutex> l(mutex_);
      ++bad_samples_;
      last_error_ = decoded ? "sample without orientation" : err;
      return;
    }
    s.quaternion = q;
    const double qn = std::sqrt(s.quaternion[0] * s.quaternion[0] + s.quaternion[1] * s.quaternion[1] +
                                s.quaternion[2] * s.quaternion[2] + s.quaternion[3] * s.quaternion[3]);
    if (!std::isfinite(qn) || std::abs(qn - 1.0) > 0.01) {  // a checksum-valid frame with nonsense in it
      std::lock_guard<std::mutex> l(mutex_);
      ++bad_samples_;
      last_error_ = "orientation not a unit quaternion";
      return;
    }
    sensor_msgs::ImuPtr imu(new sensor_msgs::Imu);
    // The device's sample time (10 kHz counter) synchronised to ROS time when it sends one; else the arrival.
    imu->header.stamp = s.has_sample_time ? ros::Time(std::max(0.0, sync_.stamp(s.sample_time_fine, stamp.toSec()))) : stamp;
    imu->header.frame_id = frame_;
    imu->orientation.w = s.quaternion[0] / qn;
    imu->orientation.x = s.quaternion[1] / qn;
    imu->orientation.y = s.quaternion[2] / qn;
    imu->orientation.z = s.quaternion[3] / qn;
    const double rp = sigma_rp_deg_ * M_PI / 180.0, yw = sigma_yaw_deg_ * M_PI / 180.0;
    imu->orientation_covariance = {rp * rp, 0, 0, 0, rp * rp, 0, 0, 0, yw * yw};
    if (s.has_rate_of_turn) {
      imu->angular_velocity.x = s.rate_of_turn[0], imu->angular_velocity.y = s.rate_of_turn[1], imu->angular_velocity.z = s.rate_of_turn[2];
    } else {
      imu->angular_velocity_covariance[0] = -1;  // not provided (REP 145)
    }
    if (s.has_acceleration) {
      imu->linear_acceleration.x = s.acceleration[0], imu->linear_acceleration.y = s.acceleration[1], imu->linear_acceleration.z = s.acceleration[2];
    } else {
      imu->linear_acceleration_covariance[0] = -1;
    }
    imu_pub_.publish(imu);
    if (s.has_magnetic) {
      sensor_msgs::MagneticFieldPtr mag(new sensor_msgs::MagneticField);
      mag->header = imu->header;
      // The device reports the field normalised to the local field at calibration (a.u.), not in tesla.
      mag->magnetic_field.x = s.magnetic[0], mag->magnetic_field.y = s.magnetic[1], mag->magnetic_field.z = s.magnetic[2];
      mag_pub_.publish(mag);
    }
    std::lock_guard<std::mutex> l(mutex_);
    if (s.has_counter && have_counter_ && static_cast<uint16_t>(last_counter_ + 1) != s.counter)
      lost_samples_ += static_cast<uint16_t>(s.counter - last_counter_ - 1);
    last_counter_ = s.counter;
    have_counter_ = s.has_counter;
    ++samples_;
    last_data_ = std::chrono::steady_clock::now();
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> l(mutex_);
    const auto& ps = parser_.stats();
    if (!connected_) st.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "not connected: " + last_error_);
    else if (ps.bad_checksum + bad_samples_ > 0) st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "measuring; corrupt frames dropped");
    else st.summary(diagnostic_msgs::DiagnosticStatus::OK, "measuring");
    st.add("port", port_);
    st.add("samples published", samples_);
    st.add("samples dropped: no ROS time yet", no_clock_);
    st.add("samples lost (packet counter gaps)", lost_samples_);
    st.add("frames dropped: bad checksum", ps.bad_checksum);
    st.add("samples dropped: undecodable", bad_samples_);
    st.add("device errors", device_errors_);
    st.add("connections", connects_);
    st.add("connections lost", disconnects_);
    st.add("last error", last_error_);
  }

  static constexpr uint16_t kLegacyMode = 0x0006;  // legacy output mode: calibrated data + orientation
  std::string port_ = "/dev/ttyUSB1", frame_, last_error_, format_ = "mtdata2";
  bool legacy_ = false;
  uint32_t legacy_settings_ = 0x1;
  int baud_ = 115200, rate_ = 100, filter_profile_ = 0;
  double data_timeout_ = 0.5, sigma_rp_deg_ = 0.5, sigma_yaw_deg_ = 1.0;
  Backoff backoff_;
  ClockSync sync_{100, 32, 1e-4};
  SerialPort serial_;
  xbus::StreamParser parser_;
  std::atomic<bool> running_{false}, connected_{false};
  std::chrono::steady_clock::time_point last_data_;
  uint16_t last_counter_ = 0;
  bool have_counter_ = false;
  unsigned long no_clock_ = 0, samples_ = 0, lost_samples_ = 0, bad_samples_ = 0, device_errors_ = 0, connects_ = 0, disconnects_ = 0;
  std::mutex mutex_;
  std::thread thread_;
  ros::Publisher imu_pub_, mag_pub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer diag_timer_;
};

}  // namespace rescue_drivers

PLUGINLIB_EXPORT_CLASS(rescue_drivers::XsensNodelet, nodelet::Nodelet)
