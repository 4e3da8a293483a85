// Hokuyo URG-04LX driver (SCIP 2.0 over serial or USB-ACM; rescue_drivers/scip2.h). Handshake (QT, SCIP2.0, VV, PP,
// BM), then continuous MD scans (or, with ~scan_mode polled, a GD scan at ~poll_rate: e.g. one per position of a
// tilting mount) published as sensor_msgs/LaserScan on "scan" with the device's own angles and limits
// (from PP) and stamps from the sensor's clock synchronised with the host's. Every reply's checksums are checked: a
// corrupt or truncated reply is dropped and counted, never published. A device that stops answering, or is
// unplugged, is reopened with exponential back-off; the driver keeps running. Diagnostics: state, rate, drops,
// reconnects, the device's identity.
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>

#include "rescue_drivers/backoff.h"
#include "rescue_drivers/scip2.h"
#include "rescue_drivers/serial_port.h"
#include "rescue_common/ros_frames.h"

namespace rescue_drivers {

class HokuyoNodelet : public nodelet::Nodelet {
 public:
  ~HokuyoNodelet() override {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param("port", port_, port_);
    pnh.param("baud", baud_, baud_);
    pnh.param("cluster", cluster_, cluster_);
    std::string mode = "continuous";
    pnh.param("scan_mode", mode, mode);
    pnh.param("poll_rate", poll_rate_, poll_rate_);
    if (mode != "continuous" && mode != "polled") NODELET_ERROR("hokuyo: ~scan_mode must be continuous or polled, not '%s'; continuous", mode.c_str());
    polled_ = mode == "polled";
    if (!(poll_rate_ > 0)) poll_rate_ = 10.0;
    pnh.param("scan_timeout", scan_timeout_, scan_timeout_);
    double backoff_min = 0.5, backoff_max = 8.0;
    pnh.param("reconnect_min", backoff_min, backoff_min);
    pnh.param("reconnect_max", backoff_max, backoff_max);
    backoff_.set(backoff_min, backoff_max);
    pnh.param("time_sync_window", sync_window_, sync_window_);
    pnh.param("device_clock_is_ros_time", same_clock_, same_clock_);
    std::string frame = "laser";
    pnh.param("frame_id", frame, frame);
    frame_ = rescue_common::prefixedFrame(rescue_common::tfPrefix(pnh, nh.getNamespace()), frame);
    pub_ = nh.advertise<sensor_msgs::LaserScan>("scan", 10);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID("hokuyo " + port_);
    diagnostics_->add("device", this, &HokuyoNodelet::diagnose);
    min_freq_ = 5.0, max_freq_ = 15.0;
    freq_.reset(new diagnostic_updater::FrequencyStatus(diagnostic_updater::FrequencyStatusParam(&min_freq_, &max_freq_, 0.1, 5)));
    diagnostics_->add(*freq_);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    running_ = true;
    thread_ = std::thread(&HokuyoNodelet::run, this);
  }

 private:
  // One request, its reply (other replies that arrive meanwhile, e.g. late MD scans, are skipped).
  bool request(const std::string& cmd, scip2::Response* out, double timeout_s) {
    std::string err;
    if (!serial_.write(cmd, &err)) return note("write: " + err);
    const std::string op = cmd.substr(0, 2);
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    char buf[4096];
    while (running_ && std::chrono::steady_clock::now() < until) {
      const int n = serial_.read(buf, sizeof buf, 50, &err);
      if (n < 0) return note("read: " + err);
      parser_.feed(buf, n);
      scip2::Response r;
      while (parser_.next(&r))
        if (r.echo.compare(0, 2, op) == 0) {
          *out = r;
          return true;
        }
    }
    return note("no reply to " + op);
  }

  bool note(const std::string& e) {
    std::lock_guard<std::mutex> l(mutex_);
    last_error_ = e;
    return false;
  }

  bool connect() {
    std::string err;
    if (!serial_.open(port_, baud_, &err)) return note(err);
    parser_.clear();
    scip2::Response r;
    // Stop a stream left running by a previous session, then switch a SCIP 1.1 firmware to 2.0.
    serial_.write("QT\n", &err);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    serial_.flushInput();
    request("SCIP2.0\n", &r, 0.5);
    if (!request("VV\n", &r, 1.0)) return false;
    auto vv = scip2::decodeParameters(r);
    if (!request("PP\n", &r, 1.0)) return false;
    scip2::SensorParameters p;
    if (!scip2::sensorParameters(r, &p)) return note("PP reply without the sensor's parameters");
    if (!request("BM\n", &r, 1.0)) return false;
    if (r.status != "00" && r.status != "02") return note("BM refused: status " + r.status);
    if (!polled_) {
      if (!request(scip2::mdCommand(p.amin, p.amax, cluster_, 0, 0), &r, 1.0)) return false;
      if (r.status != "00") return note("MD refused: status " + r.status);
    }
    std::lock_guard<std::mutex> l(mutex_);
    params_ = p;
    serial_number_ = vv.count("SERI") ? vv["SERI"] : "";
    firmware_ = vv.count("FIRM") ? vv["FIRM"] : "";
    sync_ = scip2::ClockSync(static_cast<size_t>(std::max(1, sync_window_)));
    sync_.setSameClock(same_clock_);
    connected_ = true;
    gd_outstanding_ = false;
    ++connects_;
    return true;
  }

  void run() {
    char buf[8192];
    while (running_ && ros::ok()) {
      if (!serial_.isOpen() || !connected_) {
        if (connect()) {
          backoff_.reset();
          last_scan_ = std::chrono::steady_clock::now();
          NODELET_INFO("hokuyo: streaming from %s (serial %s)", port_.c_str(), serial_number_.c_str());
        } else {
          serial_.close();
          NODELET_WARN_THROTTLE(10.0, "hokuyo: %s: %s; retrying in %.1f s", port_.c_str(), last_error_.c_str(), backoff_.delay());
          backoff_.wait([this] { return running_.load(); });
          continue;
        }
      }
      std::string err;
      // Polled: one GD at a time (a URG answers each with its next scan; more would queue up and age), at most at
      // poll_rate, and again after three scan periods without an answer (what came of it is dropped unfinished).
      const auto now = std::chrono::steady_clock::now();
      const auto gd_timeout = std::chrono::duration<double>(3.0 * 60.0 / std::max(1, params_.scan_rpm));
      if (polled_ && gd_outstanding_ && now - gd_sent_ > gd_timeout) {
        parser_.clear();
        gd_outstanding_ = false;
        std::lock_guard<std::mutex> l(mutex_);
        ++gd_unanswered_;
      }
      if (polled_ && now >= next_poll_ && !gd_outstanding_) {
        next_poll_ = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1.0 / poll_rate_));
        gd_outstanding_ = true;
        gd_sent_ = now;
        scip2::SensorParameters p;
        {
          std::lock_guard<std::mutex> l(mutex_);
          p = params_;
        }
        if (!serial_.write(scip2::gdCommand(p.amin, p.amax, cluster_), &err)) {
          lost("write: " + err);
          continue;
        }
      }
      const int n = serial_.read(buf, sizeof buf, polled_ ? 10 : 100, &err);
      if (n < 0) {
        lost("device gone: " + err);
        continue;
      }
      const double received = ros::Time::now().toSec();
      parser_.feed(buf, n);
      scip2::Response r;
      const unsigned long rejected = parser_.stats().bad_checksum + parser_.stats().malformed;
      while (parser_.next(&r)) handle(r, received);
      // A reply that arrived corrupt still answered the outstanding GD: poll again without waiting for the timeout.
      if (polled_ && parser_.stats().bad_checksum + parser_.stats().malformed > rejected) gd_outstanding_ = false;
      {
        std::lock_guard<std::mutex> l(mutex_);
        parser_stats_ = parser_.stats();
      }
      if (std::chrono::steady_clock::now() - last_scan_ > std::chrono::duration<double>(scan_timeout_))
        lost("no scan for " + std::to_string(scan_timeout_) + " s");
    }
    std::string err;
    if (serial_.isOpen()) serial_.write("QT\n", &err);
  }

  void lost(const std::string& why) {
    NODELET_WARN("hokuyo: %s: %s; reconnecting", port_.c_str(), why.c_str());
    note(why);
    serial_.close();
    std::lock_guard<std::mutex> l(mutex_);
    connected_ = false;
    ++disconnects_;
  }

  void handle(const scip2::Response& r, double received) {
    const std::string op = r.echo.substr(0, 2);
    if (op != (polled_ ? "GD" : "MD")) return;
    if (polled_) gd_outstanding_ = false;
    // A scan comes with status 99 in an MD stream, 00 as the answer to GD.
    const std::string ok_status = polled_ ? "00" : "99";
    scip2::ScanData s;
    std::string err;
    if (r.status != ok_status || !scip2::decodeScan(r, &s, &err)) {
      std::lock_guard<std::mutex> l(mutex_);
      ++bad_scans_;
      last_error_ = r.status != ok_status ? op + " status " + r.status : err;
      return;
    }
    scip2::SensorParameters p;
    {
      std::lock_guard<std::mutex> l(mutex_);
      p = params_;
    }
    sensor_msgs::LaserScanPtr m(new sensor_msgs::LaserScan);
    const double step = 2.0 * M_PI / p.ares;
    m->header.frame_id = frame_;
    m->angle_min = static_cast<float>((s.start_step - p.afrt) * step);
    m->angle_increment = static_cast<float>(s.cluster * step);
    m->angle_max = static_cast<float>(m->angle_min + (s.ranges.size() - 1) * m->angle_increment);
    m->scan_time = static_cast<float>(60.0 / std::max(1, p.scan_rpm));
    m->time_increment = static_cast<float>(m->scan_time / p.ares * s.cluster);
    m->range_min = p.dmin * 1e-3f;
    m->range_max = p.dmax * 1e-3f;
    m->ranges.resize(s.ranges.size());
    for (size_t i = 0; i < s.ranges.size(); ++i)
      // Below DMIN the URG reports an error code (mostly: nothing within range): no return (REP 117).
      m->ranges[i] = s.ranges[i] < static_cast<uint32_t>(p.dmin) ? std::numeric_limits<float>::infinity() : s.ranges[i] * 1e-3f;
    {
      std::lock_guard<std::mutex> l(mutex_);
      if (received <= 0.0) {  // simulated time not running yet: a stamp cannot be given (nor a sample taken)
        ++no_clock_;
        return;
      }
      m->header.stamp = ros::Time(std::max(0.0, sync_.stamp(s.timestamp, received)));
      ++scans_;
    }
    last_scan_ = std::chrono::steady_clock::now();
    freq_->tick();
    pub_.publish(m);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!connected_) st.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "not connected: " + last_error_);
    else if (parser_stats_.bad_checksum + parser_stats_.malformed + bad_scans_ > 0)
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "streaming; corrupt replies dropped");
    else st.summary(diagnostic_msgs::DiagnosticStatus::OK, "streaming");
    st.add("port", port_);
    st.add("serial", serial_number_);
    st.add("firmware", firmware_);
    st.add("scans published", scans_);
    st.add("scans dropped: no ROS time yet", no_clock_);
    if (polled_) st.add("GD requests unanswered", gd_unanswered_);
    st.add("replies dropped: bad checksum", parser_stats_.bad_checksum);
    st.add("replies dropped: malformed", parser_stats_.malformed);
    st.add("scans dropped: undecodable", bad_scans_);
    st.add("bytes discarded", parser_stats_.bytes_dropped);
    st.add("connections", connects_);
    st.add("connections lost", disconnects_);
    st.add("last error", last_error_);
  }

  std::string port_ = "/dev/ttyACM0", frame_;
  int baud_ = 115200, cluster_ = 1, sync_window_ = 100;
  bool same_clock_ = false;  // the sensor's clock is ROS time (an emulator under rescue_sim)
  bool polled_ = false;      // GD scans at poll_rate_ instead of the MD stream
  double poll_rate_ = 10.0;  // Hz
  std::chrono::steady_clock::time_point next_poll_, gd_sent_;
  bool gd_outstanding_ = false;
  unsigned long gd_unanswered_ = 0;
  unsigned long no_clock_ = 0;  // scans dropped before ROS time started (use_sim_time, no /clock yet)
  double scan_timeout_ = 1.0;
  Backoff backoff_;
  SerialPort serial_;
  scip2::StreamParser parser_;
  scip2::ParserStats parser_stats_;
  scip2::SensorParameters params_;
  scip2::ClockSync sync_;
  std::string serial_number_, firmware_, last_error_;
  std::atomic<bool> running_{false}, connected_{false};
  std::chrono::steady_clock::time_point last_scan_;
  unsigned long scans_ = 0, bad_scans_ = 0, connects_ = 0, disconnects_ = 0;
  double min_freq_, max_freq_;
  std::mutex mutex_;
  std::thread thread_;
  ros::Publisher pub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> freq_;
  ros::WallTimer diag_timer_;
};

}  // namespace rescue_drivers

PLUGINLIB_EXPORT_CLASS(rescue_drivers::HokuyoNodelet, nodelet::Nodelet)
