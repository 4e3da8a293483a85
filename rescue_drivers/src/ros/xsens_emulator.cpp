// An Xsens MTi that is not there: a pseudo-terminal linked at ~link speaking Xbus (device side xbus::Device of
// rescue_drivers/xbus.h). While measuring it turns each sensor_msgs/Imu it is fed on "imu_in" (e.g. rescue_sim's
// imu/data) into an MTData2 message (quaternion, acceleration, rate of turn, a magnetic field from the heading,
// packet counter, sample time); configured like a legacy MTi/MTx instead (SetOutputMode, SetOutputSettings,
// SetPeriod), it sends the legacy MTData in that layout. Faults on "~fault"
// as the other emulators (rescue_drivers/emulated_faults.h).
#include <cmath>
#include <memory>

#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <std_msgs/String.h>

#include "rescue_common/ros_pace.h"
#include "rescue_drivers/emulated_faults.h"
#include "rescue_drivers/serial_port.h"
#include "rescue_drivers/xbus.h"

using namespace rescue_drivers;

class XsensEmulator {
 public:
  XsensEmulator(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    std::string link = "/tmp/xsens_emulator";
    pnh.param("link", link, link);
    pty_.reset(new PseudoTerminal(link));
    std::string err;
    if (!pty_->plug(&err)) ROS_FATAL("xsens_emulator: %s", err.c_str());
    ROS_INFO("xsens_emulator: MTi on %s", link.c_str());
    imu_sub_ = nh.subscribe("imu_in", 50, &XsensEmulator::onImu, this);
    pace_.init(nh, ros::this_node::getName(), imu_sub_, 0.1);  // keeps up with a pacing simulator
    fault_sub_ = pnh.subscribe("fault", 10, &XsensEmulator::onFault, this);
    timer_ = nh.createWallTimer(ros::WallDuration(0.002), [this](const ros::WallTimerEvent&) { poll(); });
  }

 private:
  void onFault(const std_msgs::String::ConstPtr& m) {
    double unplug_for;
    if (!faults_.command(m->data, ros::WallTime::now().toSec(), &unplug_for)) {
      ROS_WARN("xsens_emulator: unknown fault '%s'", m->data.c_str());
      return;
    }
    if (unplug_for > 0) {
      pty_->unplug();
      device_ = xbus::Device();  // powered off
      replug_at_ = ros::WallTime::now() + ros::WallDuration(unplug_for);
    }
    ROS_INFO("xsens_emulator: fault %s", m->data.c_str());
  }

  void send(const xbus::Message& m, bool faulty) {
    const auto b = xbus::encode(m);
    std::string bytes(b.begin(), b.end());
    if (faults_.silent(ros::WallTime::now().toSec()) || !pty_->plugged()) return;
    pty_->write(faulty ? faults_.apply(bytes, 4) : bytes);
  }

  void onImu(const sensor_msgs::Imu::ConstPtr& i) {
    xbus::Sample s;
    s.has_quaternion = s.has_acceleration = s.has_rate_of_turn = s.has_magnetic = s.has_sample_time = true;
    s.quaternion = {i->orientation.w, i->orientation.x, i->orientation.y, i->orientation.z};
    s.acceleration = {i->linear_acceleration.x, i->linear_acceleration.y, i->linear_acceleration.z};
    s.rate_of_turn = {i->angular_velocity.x, i->angular_velocity.y, i->angular_velocity.z};
    const double yaw = tf2::getYaw(i->orientation);
    s.magnetic = {std::cos(yaw), -std::sin(yaw), -0.8};  // north in the sensor frame, dipping down
    s.sample_time_fine =
        static_cast<uint32_t>(static_cast<uint64_t>(std::llround(i->header.stamp.toSec() * 1e4)) & 0xFFFFFFFFu);
    if (auto m = device_.measurement(s)) send(*m, true);
    pace_.processed(i->header.stamp);
  }

  void poll() {
    if (!pty_->plugged()) {
      std::string err;
      if (!replug_at_.isZero() && ros::WallTime::now() >= replug_at_ && pty_->plug(&err)) {
        ROS_INFO("xsens_emulator: plugged in again");
        replug_at_ = ros::WallTime();
        parser_ = xbus::StreamParser();
      }
      return;
    }
    char buf[512];
    const int n = pty_->read(buf, sizeof buf, 0);
    if (n <= 0) return;
    parser_.feed(reinterpret_cast<const uint8_t*>(buf), n);
    xbus::Message m;
    while (parser_.next(&m))
      for (const xbus::Message& r : device_.handle(m)) send(r, false);
  }

  std::unique_ptr<PseudoTerminal> pty_;
  xbus::StreamParser parser_;
  EmulatedFaults faults_;
  xbus::Device device_;
  ros::WallTime replug_at_;
  ros::Subscriber imu_sub_, fault_sub_;
  ros::WallTimer timer_;
  rescue_common::PaceReporter pace_;
};

int main(int argc, char** argv) {
  ros::init(argc, argv, "xsens_emulator");
  ros::NodeHandle nh, pnh("~");
  XsensEmulator e(nh, pnh);
  ros::spin();
  return 0;
}
