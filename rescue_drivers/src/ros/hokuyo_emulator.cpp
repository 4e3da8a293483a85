// A Hokuyo URG-04LX that is not there: opens a pseudo-terminal linked at ~link (e.g. /tmp/zerg1_hokuyo) and speaks
// SCIP 2.0 on it (rescue_drivers::scip2::Device), streaming the scans it is fed on "scan_in" (sensor_msgs/LaserScan,
// e.g. rescue_sim's) as MD replies at the URG's own step angles, with the device clock taken from their stamps. Faults
// on command
// ("~fault", std_msgs/String): "corrupt N" (a flipped bit in each of the next N scan replies), "garbage N" (junk
// bytes before the next N replies), "truncate N" (the next N replies cut in half), "silence S" (no reply for S
// seconds), "unplug S" (the terminal disappears for S seconds, then a new one is linked in its place).
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>

#include "rescue_common/ros_pace.h"
#include "rescue_drivers/emulated_faults.h"
#include "rescue_drivers/scip2.h"
#include "rescue_drivers/serial_port.h"

using namespace rescue_drivers;

class HokuyoEmulator {
 public:
  HokuyoEmulator(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    std::string link = "/tmp/hokuyo_emulator";
    pnh.param("link", link, link);
    int beams = 683;
    pnh.param("beams", beams, beams);
    pnh.param("dmin", params_.dmin, params_.dmin);
    pnh.param("dmax", params_.dmax, params_.dmax);
    pnh.param("serial", params_.serial, std::string("EMU0000001"));
    params_.amax = params_.amin + beams - 1;  // the rescue_sim laser's 683 beams over steps 44..726
    device_.reset(new scip2::Device(params_));
    pty_.reset(new PseudoTerminal(link));
    std::string err;
    if (!pty_->plug(&err)) ROS_FATAL("hokuyo_emulator: %s", err.c_str());
    ROS_INFO("hokuyo_emulator: URG-04LX on %s", link.c_str());
    scan_sub_ = nh.subscribe("scan_in", 10, &HokuyoEmulator::onScan, this);
    // Under a pacing simulator the device keeps up with it: a late emulator would look like a silent sensor.
    pace_.init(nh, ros::this_node::getName(), scan_sub_, 0.1);
    fault_sub_ = pnh.subscribe("fault", 10, &HokuyoEmulator::onFault, this);
    timer_ = nh.createWallTimer(ros::WallDuration(0.005), [this](const ros::WallTimerEvent&) { poll(); });
  }

 private:
  void onFault(const std_msgs::String::ConstPtr& m) {
    double unplug_for;
    if (!faults_.command(m->data, ros::WallTime::now().toSec(), &unplug_for)) {
      ROS_WARN("hokuyo_emulator: unknown fault '%s'", m->data.c_str());
      return;
    }
    if (unplug_for > 0) {
      pty_->unplug();
      pending_gd_.clear();
      replug_at_ = ros::WallTime::now() + ros::WallDuration(unplug_for);
    }
    ROS_INFO("hokuyo_emulator: fault %s", m->data.c_str());
  }

  bool silent() const { return faults_.silent(ros::WallTime::now().toSec()); }

  void send(const std::string& bytes) {
    if (bytes.empty() || silent() || !pty_->plugged()) return;
    pty_->write(faults_.apply(bytes, 30));  // past the echo and status: the data lines' checksums are tested
  }

  // The device measures at its own angles (step k at (k - AFRT) 2 pi / ARES): each step takes the fed beam nearest
  // its angle, so that a scan of any geometry (rescue_sim's spans 240 deg evenly) becomes what a URG would see.
  void onScan(const sensor_msgs::LaserScan::ConstPtr& s) {
    const int steps = params_.amax - params_.amin + 1;
    std::vector<uint32_t> mm(steps, 0);
    const bool angles_ok = std::isfinite(s->angle_min) && std::isfinite(s->angle_increment) && s->angle_increment > 0;
    for (int k = 0; k < steps; ++k) {
      const double angle = (params_.amin + k - params_.afrt) * 2.0 * M_PI / params_.ares;
      const long j = angles_ok ? std::lround((angle - s->angle_min) / s->angle_increment) : k;
      if (j < 0 || j >= static_cast<long>(s->ranges.size())) continue;
      const float r = s->ranges[j];
      // No return (inf) or beyond reach: the URG's error code 0 ("no object in range"); a failed reading (NaN, REP
      // 117: glass, a black surface) its code 1 ("reflected light has low intensity").
      if (std::isnan(r))
        mm[k] = 1;
      else if (std::isfinite(r) && r * 1000.0f >= params_.dmin && r * 1000.0f <= params_.dmax)
        mm[k] = static_cast<uint32_t>(std::lround(r * 1000.0f));
    }
    send(device_->scanReply(
        mm, static_cast<uint32_t>(static_cast<uint64_t>(s->header.stamp.toNSec() / 1000000ULL) & 0xFFFFFF)));
    pace_.processed(s->header.stamp);
    if (!pending_gd_.empty()) {
      send(device_->handle(pending_gd_));
      pending_gd_.clear();
    }
  }

  void poll() {
    if (!pty_->plugged()) {
      if (!replug_at_.isZero() && ros::WallTime::now() >= replug_at_) {
        std::string err;
        if (pty_->plug(&err)) ROS_INFO("hokuyo_emulator: plugged in again at %s", pty_->linkPath().c_str());
        replug_at_ = ros::WallTime();
        pending_.clear();
      }
      return;
    }
    char buf[1024];
    const int n = pty_->read(buf, sizeof buf, 0);
    if (n <= 0) return;
    pending_.append(buf, n);
    for (size_t e; (e = pending_.find('\n')) != std::string::npos;) {
      const std::string cmd = pending_.substr(0, e);
      pending_.erase(0, e + 1);
      // A polled scan (GD/GS) is answered, as by a URG, with the next scan it measures (the next one fed), and
      // meets the same faults as MD's replies.
      if ((cmd.compare(0, 2, "GD") == 0 || cmd.compare(0, 2, "GS") == 0) && device_->laserOn())
        pending_gd_ = cmd;
      else if (!silent())
        pty_->write(device_->handle(cmd));
    }
    if (pending_.size() > 4096) pending_.clear();
  }

  scip2::SensorParameters params_;
  std::unique_ptr<scip2::Device> device_;
  std::string pending_gd_;  // a GD/GS command waiting for the next measured scan
  std::unique_ptr<PseudoTerminal> pty_;
  std::string pending_;
  EmulatedFaults faults_;
  ros::WallTime replug_at_;
  ros::Subscriber scan_sub_, fault_sub_;
  ros::WallTimer timer_;
  rescue_common::PaceReporter pace_;
};

int main(int argc, char** argv) {
  ros::init(argc, argv, "hokuyo_emulator");
  ros::NodeHandle nh, pnh("~");
  HokuyoEmulator e(nh, pnh);
  ros::spin();
  return 0;
}
