// The ROS side the four serial driver nodelets share: the runner of their protocol session (serial_device.h) with
// ROS time for stamps and the nodelet's log, and the diagnostics every one of them reports (port, connection,
// reconnections, the last error), to which each adds its own. ROS side.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include "rescue_drivers/serial_device.h"

namespace rescue_drivers {

class SerialDriverNodelet : public nodelet::Nodelet {
 public:
  ~SerialDriverNodelet() override { stopDevice(); }

 protected:
  // Starts the worker thread on `session`; `name` prefixes the log lines ("hokuyo: ...").
  void startDevice(const std::string& name, const SerialDeviceOptions& options, DeviceSession& session) {
    name_ = name;
    runner_.reset(new SerialDeviceRunner(
        options, session, [] { return ros::Time::now().toSec(); },
        [this](SerialDeviceRunner::Level level, const std::string& line) {
          if (level == SerialDeviceRunner::Level::INFO)
            NODELET_INFO("%s: %s", name_.c_str(), line.c_str());
          else
            NODELET_WARN_THROTTLE(10.0, "%s: %s", name_.c_str(), line.c_str());
        }));
    runner_->start();
  }
  // Stops the worker first: a derived nodelet's session must outlive it, so its destructor calls this too.
  void stopDevice() {
    if (runner_) runner_->stop();
  }

  // The diagnostics updater with one task: the device. `status` sets the summary and adds the driver's own counts;
  // the port, connection counts and last error are added here.
  void setupDiagnostics(
      ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& hardware_id, const std::string& task,
      std::function<void(diagnostic_updater::DiagnosticStatusWrapper&, const SerialDeviceStatus&)> status) {
    status_ = std::move(status);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(hardware_id);
    diagnostics_->add(task, this, &SerialDriverNodelet::diagnose);
    diag_timer_ =
        nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
  }
  diagnostic_updater::Updater& diagnostics() { return *diagnostics_; }
  SerialDeviceStatus deviceStatus() const { return runner_ ? runner_->status() : SerialDeviceStatus(); }

 private:
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st) {
    const SerialDeviceStatus s = deviceStatus();
    if (!s.connected) st.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "not connected: " + s.last_error);
    status_(st, s);
    st.add("port", runner_ ? runner_->options().port : "");
    st.add("connections", s.connects);
    st.add("connections lost", s.disconnects);
    st.add("last error", s.last_error);
  }

  std::string name_;
  std::unique_ptr<SerialDeviceRunner> runner_;
  std::function<void(diagnostic_updater::DiagnosticStatusWrapper&, const SerialDeviceStatus&)> status_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer diag_timer_;
};

}  // namespace rescue_drivers
