// A CardS12 that is not there: a pseudo-terminal linked at ~link speaking the MCU protocol (rescue_drivers/mcu.h,
// doc/mcu_protocol.md), with the MCU's watchdog (rescue_drivers::mcu::Device). Two ways to move:
//  - on its own (~feed false, for tests): the commanded side speeds turn the wheel encoders, the flipper relays the
//    flipper potentiometers, at ~rate Hz of wall time; the releaser holds ~tags tags.
//  - fed by rescue_sim (~feed true): a sensor frame per "wheel_encoders_in" (Zerg) or "mcu_state_in" (Lurker)
//    message, with the simulator's ticks, flippers, battery and tag count; the commands it receives go to the
//    simulator as "cmd_vel_out" (geometry_msgs/Twist, while the side speeds are not zero, and one stop when they
//    become zero or the watchdog trips) and "lurker_cmd_out"; a release calls the service "deploy_tag_out".
// Faults on "~fault" (std_msgs/String) as the other emulators (rescue_drivers/emulated_faults.h), plus "deaf S".
#include <chrono>
#include <cmath>
#include <memory>

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <rescue_msgs/DeployTag.h>
#include <rescue_msgs/LurkerCommand.h>
#include <rescue_msgs/McuState.h>
#include <rescue_msgs/WheelEncoders.h>

#include "rescue_common/ros_pace.h"
#include "rescue_drivers/emulated_faults.h"
#include "rescue_drivers/mcu.h"
#include "rescue_drivers/serial_port.h"

using namespace rescue_drivers;

class McuEmulator {
 public:
  McuEmulator(ros::NodeHandle& nh, ros::NodeHandle& pnh) : device_(ident(pnh)) {
    std::string link = "/tmp/mcu_emulator";
    pnh.param("link", link, link);
    pnh.param("feed", feed_, feed_);
    pnh.param("track_width", track_width_, track_width_);
    pnh.param("battery", battery_, battery_);
    int tags = 30;
    pnh.param("tags", tags, tags);
    tags_ = static_cast<uint8_t>(std::clamp(tags, 0, 255));
    lurker_ = device_.ident().robot == mcu::LURKER;
    if (lurker_) front_ = rear_ = 0.0;
    pty_.reset(new PseudoTerminal(link));
    std::string err;
    if (!pty_->plug(&err)) ROS_FATAL("mcu_emulator: %s", err.c_str());
    ROS_INFO("mcu_emulator: %s MCU on %s (%s, watchdog %u ms)", lurker_ ? "Lurker" : "Zerg", link.c_str(),
             feed_ ? "fed by the simulator" : "on its own", device_.ident().watchdog_ms);
    fault_sub_ = pnh.subscribe("fault", 10, &McuEmulator::onFault, this);
    if (feed_) {
      if (lurker_)
        state_sub_ = nh.subscribe("mcu_state_in", 50, &McuEmulator::onState, this);
      else {
        enc_sub_ = nh.subscribe("wheel_encoders_in", 100, &McuEmulator::onEncoders, this);
        state_sub_ = nh.subscribe("mcu_state_in", 50, &McuEmulator::onState, this);
      }
      // Its sensor frames follow the simulator's: under a pacing simulator it keeps up, as a real MCU would.
      pace_.init(nh, ros::this_node::getName(), lurker_ ? state_sub_ : enc_sub_, 0.1);
      cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel_out", 10);
      if (lurker_) lurker_pub_ = nh.advertise<rescue_msgs::LurkerCommand>("lurker_cmd_out", 10);
      release_client_ = nh.serviceClient<rescue_msgs::DeployTag>("deploy_tag_out");
    } else {
      const double period = 1.0 / std::max(1, static_cast<int>(device_.ident().rate_hz));
      frame_timer_ =
          nh.createWallTimer(ros::WallDuration(period), [this](const ros::WallTimerEvent&) { standaloneFrame(); });
    }
    timer_ = nh.createWallTimer(ros::WallDuration(0.002), [this](const ros::WallTimerEvent&) { poll(); });
  }

 private:
  static mcu::Ident ident(ros::NodeHandle& pnh) {
    mcu::Ident id;
    std::string robot = "zerg";
    int rate = id.rate_hz, watchdog = id.watchdog_ms;
    double tpm = id.ticks_per_meter;
    pnh.param("robot", robot, robot);
    pnh.param("rate", rate, rate);
    pnh.param("watchdog_ms", watchdog, watchdog);
    pnh.param("ticks_per_meter", tpm, tpm);
    id.robot = robot == "lurker" ? mcu::LURKER : mcu::ZERG;
    id.rate_hz = static_cast<uint16_t>(std::clamp(rate, 1, 1000));
    id.watchdog_ms = static_cast<uint16_t>(std::clamp(watchdog, 10, 60000));
    id.ticks_per_meter = static_cast<uint32_t>(std::max(1.0, tpm));
    return id;
  }

  static double now() { return ros::WallTime::now().toSec(); }

  void onFault(const std_msgs::String::ConstPtr& m) {
    double unplug_for;
    if (!faults_.command(m->data, now(), &unplug_for)) {
      ROS_WARN("mcu_emulator: unknown fault '%s'", m->data.c_str());
      return;
    }
    if (unplug_for > 0) {
      pty_->unplug();
      replug_at_ = ros::WallTime::now() + ros::WallDuration(unplug_for);
    }
    ROS_INFO("mcu_emulator: fault %s", m->data.c_str());
  }

  void send(const mcu::Frame& f, bool faulty) {
    const auto b = mcu::encode(f);
    const std::string bytes(b.begin(), b.end());
    if (faults_.silent(now()) || !pty_->plugged()) return;
    pty_->write(faulty ? faults_.apply(bytes, 3) : bytes);
  }

  void sensorFrame(uint32_t mcu_time_us) {
    mcu::SensorFrame s;
    s.sequence = sequence_++;
    s.mcu_time_us = mcu_time_us;
    for (int w = 0; w < 4; ++w)
      s.ticks[w] = static_cast<int32_t>(std::floor(wheel_m_[w] * device_.ident().ticks_per_meter));
    if (feed_ && !lurker_) s.ticks = fed_ticks_;
    s.battery_mv = static_cast<uint16_t>(std::clamp(battery_ * 1000.0, 0.0, 65535.0));
    auto mrad = [](double a) {
      return std::isfinite(a) ? static_cast<int16_t>(std::lround(std::clamp(a, -32.0, 32.0) * 1000.0)) : mcu::kAbsent;
    };
    s.front_flipper_mrad = mrad(front_);
    s.rear_flipper_mrad = mrad(rear_);
    const double servo = feed_ && std::isfinite(fed_tilt_) ? fed_tilt_ : device_.servoRad();
    s.servo_mrad = static_cast<int16_t>(std::lround(servo * 1000.0));
    s.tags_remaining = tags_;
    s.flags = (device_.motorsEnabled() ? mcu::MOTORS_ENABLED : 0) | (device_.tripped() ? mcu::WATCHDOG_TRIPPED : 0);
    send(mcu::encodeSensors(s), true);
  }

  // On its own: integrate what the motors were told since the last frame.
  void standaloneFrame() {
    const double t = now();
    const double dt = last_t_ > 0 ? std::min(0.2, t - last_t_) : 0.0;
    last_t_ = t;
    checkWatchdog();
    const double l = device_.leftSpeed(), r = device_.rightSpeed();
    wheel_m_[0] += l * dt, wheel_m_[2] += l * dt, wheel_m_[1] += r * dt, wheel_m_[3] += r * dt;
    if (lurker_) {
      const auto rel = device_.relays();
      front_ = std::clamp(front_ + 0.5 * rel[2] * dt, -1.5, 1.5);  // 0.5 rad/s flipper motors
      rear_ = std::clamp(rear_ + 0.5 * rel[3] * dt, -1.5, 1.5);
    }
    if (!pty_->plugged()) return;
    sensorFrame(static_cast<uint32_t>(static_cast<uint64_t>(t * 1e6) & 0xFFFFFFFFu));
  }

  void onEncoders(const rescue_msgs::WheelEncoders::ConstPtr& m) {
    for (int w = 0; w < 4; ++w) fed_ticks_[w] = m->ticks[w];
    checkWatchdog();
    if (pty_->plugged())
      sensorFrame(static_cast<uint32_t>(static_cast<uint64_t>(m->header.stamp.toSec() * 1e6) & 0xFFFFFFFFu));
    pace_.processed(m->header.stamp);
  }

  void onState(const rescue_msgs::McuState::ConstPtr& m) {
    if (std::isfinite(m->battery_voltage)) battery_ = m->battery_voltage;
    tags_ = m->tags_remaining;
    if (!lurker_) return;
    front_ = m->front_flipper_angle, rear_ = m->rear_flipper_angle;
    fed_tilt_ = m->laser_tilt_angle;  // the simulated servo's angle (the simulator does not move it on commands)
    checkWatchdog();
    if (pty_->plugged())
      sensorFrame(static_cast<uint32_t>(static_cast<uint64_t>(m->header.stamp.toSec() * 1e6) & 0xFFFFFFFFu));
    pace_.processed(m->header.stamp);
  }

  void checkWatchdog() {
    drain();
    if (!device_.update(now())) return;
    ROS_WARN("mcu_emulator: watchdog: no command for %u ms, motors stopped", device_.ident().watchdog_ms);
    forward();
  }

  // Fed mode: what the motors now do goes to the simulator.
  void forward() {
    if (!feed_) return;
    const double l = device_.leftSpeed(), r = device_.rightSpeed();
    const bool moving = l != 0.0 || r != 0.0;
    if (moving || was_moving_) {
      geometry_msgs::Twist t;
      mcu::bodyTwist(l, r, track_width_, &t.linear.x, &t.angular.z);
      cmd_pub_.publish(t);
    }
    was_moving_ = moving;
    if (lurker_) {
      const auto rel = device_.relays();
      const bool active = rel[0] || rel[1] || rel[2] || rel[3];
      if (active || relays_active_) {
        rescue_msgs::LurkerCommand c;
        c.left_track = rel[0], c.right_track = rel[1], c.front_flipper = rel[2], c.rear_flipper = rel[3];
        lurker_pub_.publish(c);
      }
      relays_active_ = active;
    }
  }

  void release(uint8_t id) {
    uint8_t result = mcu::RELEASED;
    if (!device_.motorsEnabled())
      result = mcu::MOTORS_HELD;
    else if (feed_) {
      rescue_msgs::DeployTag srv;
      if (!release_client_.call(srv))
        result = mcu::MOTORS_HELD;  // the simulator did not answer: nothing dropped
      else if (!srv.response.success)
        result = mcu::MAGAZINE_EMPTY;
      else
        tags_ = static_cast<uint8_t>(std::min<int>(255, srv.response.remaining));
    } else if (tags_ == 0) {
      result = mcu::MAGAZINE_EMPTY;
    } else {
      --tags_;
    }
    send(mcu::Frame{mcu::RELEASE_DONE, {id, result, tags_}}, false);
  }

  void poll() {
    if (!pty_->plugged()) {
      std::string err;
      if (!replug_at_.isZero() && ros::WallTime::now() >= replug_at_ && pty_->plug(&err)) {
        ROS_INFO("mcu_emulator: plugged in again");
        replug_at_ = ros::WallTime();
        parser_.clear();
      }
    }
    checkWatchdog();
  }

  // Handles every command waiting on the line. A real MCU takes bytes as they arrive (receive interrupt); the
  // emulator, a process that may be scheduled late, reads what is waiting before it judges the watchdog.
  void drain() {
    if (!pty_->plugged()) return;
    char buf[512];
    int n;
    bool drive = false;
    while ((n = pty_->read(buf, sizeof buf, 0)) > 0) {
      if (faults_.deaf(now())) continue;
      parser_.feed(reinterpret_cast<const uint8_t*>(buf), n);
      mcu::Frame cmd;
      while (parser_.next(&cmd)) {
        for (const mcu::Frame& r : device_.handle(cmd, now())) send(r, false);
        drive |= cmd.type == mcu::DRIVE_WHEELS || cmd.type == mcu::DRIVE_RELAYS || cmd.type == mcu::ENABLE;
        while (!device_.release_requests.empty()) {
          const uint8_t id = device_.release_requests.front();
          device_.release_requests.erase(device_.release_requests.begin());
          release(id);
        }
      }
    }
    if (drive) forward();
  }

  mcu::Device device_;
  std::unique_ptr<PseudoTerminal> pty_;
  mcu::StreamParser parser_;
  EmulatedFaults faults_;
  bool feed_ = false, lurker_ = false, was_moving_ = false, relays_active_ = false;
  double track_width_ = 0.36, battery_ = 24.0, last_t_ = 0.0;
  double front_ = std::nan(""), rear_ = std::nan("");
  double fed_tilt_ = std::nan("");  // rad, the fed McuState's laser tilt
  std::array<double, 4> wheel_m_{};
  std::array<int32_t, 4> fed_ticks_{};
  uint8_t tags_ = 30;
  uint16_t sequence_ = 0;
  ros::WallTime replug_at_;
  ros::Subscriber fault_sub_, enc_sub_, state_sub_;
  ros::Publisher cmd_pub_, lurker_pub_;
  ros::ServiceClient release_client_;
  ros::WallTimer timer_, frame_timer_;
  rescue_common::PaceReporter pace_;
};

int main(int argc, char** argv) {
  ros::init(argc, argv, "mcu_emulator");
  ros::NodeHandle nh, pnh("~");
  McuEmulator e(nh, pnh);
  ros::spin();
  return 0;
}
