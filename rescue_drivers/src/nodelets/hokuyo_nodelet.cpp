// Hokuyo URG-04LX driver (SCIP 2.0 over serial or USB-ACM; session rescue_drivers/scip2_host.h): continuous MD
// scans (or, with ~scan_mode polled, a GD scan at ~poll_rate: e.g. one per position of a tilting mount) published as
// sensor_msgs/LaserScan on "scan" with the device's own angles and limits (from PP) and stamps from the sensor's
// clock synchronised with the host's; readings follow REP 117 (+inf: nothing within range, NaN: a failed reading).
// Every reply's checksums are checked: a corrupt or truncated reply is dropped and counted, never published. A
// device that stops answering, or is unplugged, is reopened with exponential back-off; the driver keeps running.
// Diagnostics: state, rate, drops, reconnects, the device's identity.
#include <cmath>
#include <memory>

#include <diagnostic_updater/publisher.h>
#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/LaserScan.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_drivers/node_options.h"
#include "rescue_drivers/scip2_host.h"
#include "serial_driver.h"

namespace rescue_drivers {

class HokuyoNodelet : public SerialDriverNodelet {
 public:
  ~HokuyoNodelet() override { stopDevice(); }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    HokuyoNodeOptions o = rescue_common::loadParameters(pnh, hokuyoParameters());
    o.scip.polled = o.scan_mode == "polled";
    frame_ = rescue_common::prefixedFrame(rescue_common::tfPrefix(pnh, nh.getNamespace()), o.frame_id);
    pub_ = nh.advertise<sensor_msgs::LaserScan>("scan", 10);
    session_.reset(new scip2::HostSession(o.scip, [this](const scip2::Scan& s) { publish(s); }));
    setupDiagnostics(
        nh, pnh, "hokuyo " + o.serial.port, "device",
        [this](diagnostic_updater::DiagnosticStatusWrapper& st, const SerialDeviceStatus& dev) { diagnose(st, dev); });
    freq_.reset(new diagnostic_updater::FrequencyStatus(
        diagnostic_updater::FrequencyStatusParam(&min_freq_, &max_freq_, 0.1, 5)));
    diagnostics().add(*freq_);
    // An emulated sensor counts simulated time: it is not silent while that stands still (a paced simulator).
    o.serial.silence_on_host_clock = o.scip.device_clock_is_ros_time;
    startDevice("hokuyo", o.serial, *session_);
  }

 private:
  void publish(const scip2::Scan& s) {
    const scip2::SensorParameters& p = s.params;
    sensor_msgs::LaserScanPtr m(new sensor_msgs::LaserScan);
    const double step = 2.0 * M_PI / p.ares;
    m->header.frame_id = frame_;
    m->header.stamp = ros::Time(s.stamp);
    m->angle_min = static_cast<float>((s.data.start_step - p.afrt) * step);
    m->angle_increment = static_cast<float>(s.data.cluster * step);
    m->angle_max = static_cast<float>(m->angle_min + (s.data.ranges.size() - 1) * m->angle_increment);
    m->scan_time = static_cast<float>(60.0 / std::max(1, p.scan_rpm));
    m->time_increment = static_cast<float>(m->scan_time / p.ares * s.data.cluster);
    m->range_min = p.dmin * 1e-3f;
    m->range_max = p.dmax * 1e-3f;
    m->ranges.resize(s.data.ranges.size());
    for (size_t i = 0; i < s.data.ranges.size(); ++i) m->ranges[i] = scip2::rangeOf(s.data.ranges[i], p.dmin);
    freq_->tick();
    pub_.publish(m);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st, const SerialDeviceStatus& dev) {
    const scip2::HostStats s = session_->stats();
    if (dev.connected) {
      if (s.parser.bad_checksum + s.parser.malformed + s.bad_scans > 0)
        st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "streaming; corrupt replies dropped");
      else
        st.summary(diagnostic_msgs::DiagnosticStatus::OK, "streaming");
    }
    st.add("serial", s.serial);
    st.add("firmware", s.firmware);
    st.add("scans published", s.scans);
    st.add("scans dropped: no ROS time yet", s.no_clock);
    if (session_->options().polled) st.add("GD requests unanswered", s.gd_unanswered);
    st.add("replies dropped: bad checksum", s.parser.bad_checksum);
    st.add("replies dropped: malformed", s.parser.malformed);
    st.add("scans dropped: undecodable", s.bad_scans);
    st.add("bytes discarded", s.parser.bytes_dropped);
    st.add("last device error", s.last_error);
  }

  std::string frame_;
  std::unique_ptr<scip2::HostSession> session_;
  double min_freq_ = 5.0, max_freq_ = 15.0;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> freq_;
  ros::Publisher pub_;
};

}  // namespace rescue_drivers

PLUGINLIB_EXPORT_CLASS(rescue_drivers::HokuyoNodelet, nodelet::Nodelet)
