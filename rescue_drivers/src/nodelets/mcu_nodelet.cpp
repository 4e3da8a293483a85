// MCU driver (CardS12; protocol rescue_drivers/mcu.h, doc/mcu_protocol.md). Sensor frames become
// rescue_msgs/WheelEncoders on "wheel_encoders" (Zerg) and rescue_msgs/McuState on "mcu_state", stamped through the
// MCU's microsecond clock synchronised to ROS time. Commands go out at ~command_rate: the side speeds of the latest
// "cmd_vel" (zero once it is older than ~cmd_vel_timeout), the Lurker's relays from "lurker_cmd", the laser tilt from
// "laser_tilt" (std_msgs/Float64, rad), and a tag release on the "deploy_tag" service (rescue_msgs/DeployTag; the
// UID of the dropped tag is the RFID reader's to read). The MCU's watchdog stops every motor when the commands stop
// arriving; the driver reports a trip (log, diagnostics, McuState.watchdog_tripped) and re-arms the motors from rest
// once commands flow again. One worker thread owns the port; corrupt frames are dropped and counted; a silent or
// vanished MCU is reopened with back-off.
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/Twist.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_msgs/Float64.h>

#include <rescue_msgs/DeployTag.h>
#include <rescue_msgs/LurkerCommand.h>
#include <rescue_msgs/McuState.h>
#include <rescue_msgs/WheelEncoders.h>

#include "rescue_drivers/backoff.h"
#include "rescue_drivers/clock_sync.h"
#include "rescue_drivers/mcu.h"
#include "rescue_drivers/serial_port.h"
#include "rescue_common/ros_frames.h"

namespace rescue_drivers {

struct McuDriverOptions {
  std::string port = "/dev/ttyUSB2";  // serial device of the CardS12
  int baud = 115200;
  std::string robot = "zerg";         // zerg | lurker: checked against the MCU's IDENT
  double command_rate = 20.0;         // Hz of drive commands (must beat the MCU's watchdog)
  double cmd_vel_timeout = 0.5;       // s: an older cmd_vel (or lurker_cmd) counts as stop
  double track_width = 0.36;          // m, effective skid-steer track (Zerg wheel base)
  double max_speed = 1.0;             // m/s per side; larger commands are scaled down keeping the turn radius
  double data_timeout = 0.5;          // s without a sensor frame before the MCU counts as gone
  double release_timeout = 3.0;       // s a deploy_tag call waits for the releaser
  bool rearm_after_trip = true;       // re-arm the motors (from rest) after a watchdog trip once commands flow
  int time_sync_window = 100;         // frames over which the least-delayed clock offset is taken
  bool device_clock_is_ros_time = false;  // the MCU's clock is ROS time (an emulator under rescue_sim): no offset
  double battery_low = 22.0;          // V: diagnostics warn below
  std::string frame_id = "base_link"; // prefixed with the agent's namespace
};

class McuNodelet : public nodelet::Nodelet {
 public:
  ~McuNodelet() override {
    running_ = false;
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    McuDriverOptions& o = o_;
    pnh.param("port", o.port, o.port);
    pnh.param("baud", o.baud, o.baud);
    pnh.param("robot", o.robot, o.robot);
    pnh.param("command_rate", o.command_rate, o.command_rate);
    pnh.param("cmd_vel_timeout", o.cmd_vel_timeout, o.cmd_vel_timeout);
    pnh.param("track_width", o.track_width, o.track_width);
    pnh.param("max_speed", o.max_speed, o.max_speed);
    pnh.param("data_timeout", o.data_timeout, o.data_timeout);
    pnh.param("release_timeout", o.release_timeout, o.release_timeout);
    pnh.param("rearm_after_trip", o.rearm_after_trip, o.rearm_after_trip);
    pnh.param("time_sync_window", o.time_sync_window, o.time_sync_window);
    pnh.param("device_clock_is_ros_time", o.device_clock_is_ros_time, o.device_clock_is_ros_time);
    pnh.param("battery_low", o.battery_low, o.battery_low);
    pnh.param("frame_id", o.frame_id, o.frame_id);
    double backoff_min = 0.5, backoff_max = 8.0;
    pnh.param("reconnect_min", backoff_min, backoff_min);
    pnh.param("reconnect_max", backoff_max, backoff_max);
    backoff_.set(backoff_min, backoff_max);
    if (o.robot != "zerg" && o.robot != "lurker") {
      NODELET_ERROR("mcu: ~robot must be 'zerg' or 'lurker', not '%s'; assuming zerg", o.robot.c_str());
      o.robot = "zerg";
    }
    if (!(o.command_rate > 0)) o.command_rate = 20.0;
    agent_ = rescue_common::tfPrefix(pnh, nh.getNamespace());
    frame_ = rescue_common::prefixedFrame(agent_, o.frame_id);
    sync_ = ClockSync(static_cast<size_t>(std::max(1, o.time_sync_window)), 32, 1e-6);
    sync_.setSameClock(o.device_clock_is_ros_time);
    if (o.robot == "zerg") enc_pub_ = nh.advertise<rescue_msgs::WheelEncoders>("wheel_encoders", 100);
    state_pub_ = nh.advertise<rescue_msgs::McuState>("mcu_state", 20);
    cmd_sub_ = nh.subscribe("cmd_vel", 10, &McuNodelet::onCmdVel, this);
    if (o.robot == "lurker") lurker_sub_ = nh.subscribe("lurker_cmd", 10, &McuNodelet::onLurker, this);
    tilt_sub_ = nh.subscribe("laser_tilt", 10, &McuNodelet::onTilt, this);
    release_srv_ = nh.advertiseService("deploy_tag", &McuNodelet::onRelease, this);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID("mcu " + o.port);
    diagnostics_->add("mcu", this, &McuNodelet::diagnose);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    running_ = true;
    thread_ = std::thread(&McuNodelet::run, this);
  }

 private:
  using Clock = std::chrono::steady_clock;

  void onCmdVel(const geometry_msgs::Twist::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!std::isfinite(m->linear.x) || !std::isfinite(m->angular.z)) {
      ++bad_commands_;
      last_error_ = "non-finite cmd_vel ignored";
      return;
    }
    double left, right;
    mcu::sideSpeeds(m->linear.x, m->angular.z, o_.track_width, &left, &right);
    const double peak = std::max(std::abs(left), std::abs(right));
    if (peak > o_.max_speed) left *= o_.max_speed / peak, right *= o_.max_speed / peak;
    cmd_left_ = left, cmd_right_ = right;
    cmd_at_ = Clock::now();
  }

  void onLurker(const rescue_msgs::LurkerCommand::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    relays_ = {m->left_track, m->right_track, m->front_flipper, m->rear_flipper};
    relays_at_ = Clock::now();
  }

  void onTilt(const std_msgs::Float64::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!std::isfinite(m->data)) {
      ++bad_commands_;
      last_error_ = "non-finite laser_tilt ignored";
      return;
    }
    outbox_.push_back(mcu::setServo(m->data));
  }

  bool onRelease(rescue_msgs::DeployTag::Request&, rescue_msgs::DeployTag::Response& res) {
    std::unique_lock<std::mutex> l(mutex_);
    if (!connected_) {
      res.success = false;
      res.message = "MCU not connected";
      return true;
    }
    const uint8_t id = next_release_id_++;
    outbox_.push_back(mcu::releaseTag(id));
    const bool answered = cv_.wait_for(l, std::chrono::duration<double>(o_.release_timeout),
                                       [&] { return !running_ || releases_.count(id); });
    if (!answered || !releases_.count(id)) {
      res.success = false;
      res.message = "the releaser did not answer within " + std::to_string(o_.release_timeout) + " s";
      return true;
    }
    const auto r = releases_[id];
    releases_.erase(id);
    res.success = r.first == mcu::RELEASED;
    res.remaining = r.second;
    res.message = r.first == mcu::RELEASED ? "" : r.first == mcu::MAGAZINE_EMPTY ? "the releaser is empty"
                                                                                 : "the motors are held (e-stop or watchdog)";
    // The releaser cannot know the UID: the RFID reader reads the tag as it lands.
    return true;
  }

  bool note(const std::string& e) {
    std::lock_guard<std::mutex> l(mutex_);
    last_error_ = e;
    return false;
  }

  bool send(const mcu::Frame& f) {
    const auto b = mcu::encode(f);
    std::string err;
    if (!serial_.write(std::string(b.begin(), b.end()), &err)) return note("write: " + err);
    return true;
  }

  bool connect() {
    std::string err;
    if (!serial_.open(o_.port, o_.baud, &err)) return note(err);
    serial_.flushInput();
    parser_.clear();
    if (!send(mcu::hello())) return false;
    const auto until = Clock::now() + std::chrono::milliseconds(1000);
    char buf[512];
    while (running_ && Clock::now() < until) {
      const int n = serial_.read(buf, sizeof buf, 20, &err);
      if (n < 0) return note("read: " + err);
      parser_.feed(reinterpret_cast<const uint8_t*>(buf), n);
      mcu::Frame f;
      while (parser_.next(&f)) {
        if (f.type != mcu::IDENT) continue;  // sensor frames of a running MCU before the reply
        mcu::Ident id;
        if (!mcu::decodeIdent(f, &id, &err)) return note("IDENT: " + err);
        if (id.version != mcu::kProtocolVersion) return note("MCU speaks protocol version " + std::to_string(id.version));
        if ((id.robot == mcu::LURKER) != (o_.robot == "lurker"))
          return note(std::string("the MCU is a ") + (id.robot == mcu::LURKER ? "Lurker's" : "Zerg's") + ", ~robot is " + o_.robot);
        if (1000.0 / o_.command_rate >= id.watchdog_ms)
          NODELET_WARN("mcu: command_rate %.1f Hz is too slow for the MCU's %u ms watchdog", o_.command_rate, id.watchdog_ms);
        // Arm the motors from rest.
        if (!send(mcu::driveWheels(0, 0)) || !send(mcu::enable(true))) return false;
        std::lock_guard<std::mutex> l(mutex_);
        ident_ = id;
        connected_ = true;
        have_last_ = false;
        sync_.reset();
        ++connects_;
        return true;
      }
    }
    return note("no IDENT reply to HELLO");
  }

  void lost(const std::string& why) {
    NODELET_WARN("mcu: %s: %s; reconnecting (the MCU's watchdog stops the motors meanwhile)", o_.port.c_str(), why.c_str());
    note(why);
    serial_.close();
    std::lock_guard<std::mutex> l(mutex_);
    connected_ = false;
    ++disconnects_;
  }

  void run() {
    char buf[1024];
    auto next_command = Clock::now();
    while (running_ && ros::ok()) {
      if (!connected_) {
        if (connect()) {
          backoff_.reset();
          last_data_ = Clock::now();
          NODELET_INFO("mcu: %s on %s (%u Hz, watchdog %u ms, %u ticks/m)", o_.robot.c_str(), o_.port.c_str(),
                       ident_.rate_hz, ident_.watchdog_ms, ident_.ticks_per_meter);
        } else {
          serial_.close();
          NODELET_WARN_THROTTLE(10.0, "mcu: %s: %s; retrying in %.1f s", o_.port.c_str(), last_error_.c_str(), backoff_.delay());
          std::unique_lock<std::mutex> l(mutex_);
          // On the condition variable rather than Backoff::wait: the destructor wakes it at once.
          cv_.wait_for(l, std::chrono::duration<double>(backoff_.delay()), [this] { return !running_; });
          backoff_.grow();
          continue;
        }
      }
      const auto now = Clock::now();
      if (now >= next_command) {
        if (!sendCommands()) {
          lost("write failed: " + last_error_);
          continue;
        }
        next_command = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o_.command_rate));
      }
      const int wait_ms = static_cast<int>(std::clamp<long>(
          std::chrono::duration_cast<std::chrono::milliseconds>(next_command - Clock::now()).count(), 1, 20));
      std::string err;
      const int n = serial_.read(buf, sizeof buf, wait_ms, &err);
      if (n < 0) {
        lost("device gone: " + err);
        continue;
      }
      const ros::Time received = ros::Time::now();
      parser_.feed(reinterpret_cast<const uint8_t*>(buf), n);
      mcu::Frame f;
      while (parser_.next(&f)) handle(f, received);
      if (Clock::now() - last_data_ > std::chrono::duration<double>(o_.data_timeout))
        lost("no sensor frame for " + std::to_string(o_.data_timeout) + " s");
    }
  }

  bool sendCommands() {
    std::vector<mcu::Frame> frames;
    {
      std::lock_guard<std::mutex> l(mutex_);
      const auto now = Clock::now();
      const auto stale = std::chrono::duration<double>(o_.cmd_vel_timeout);
      const bool fresh = now - cmd_at_ < stale;
      if (rearm_pending_) {
        // After a watchdog trip: once commands flow again, stop first, then arm (the MCU starts from rest anyway).
        frames.push_back(mcu::driveWheels(0, 0));
        frames.push_back(mcu::enable(true));
        rearm_pending_ = false;
        ++rearms_;
      }
      frames.push_back(fresh ? mcu::driveWheels(cmd_left_, cmd_right_) : mcu::driveWheels(0, 0));
      if (o_.robot == "lurker") {
        const bool relays_fresh = now - relays_at_ < stale;
        frames.push_back(relays_fresh ? mcu::driveRelays(relays_[0], relays_[1], relays_[2], relays_[3])
                                      : mcu::driveRelays(0, 0, 0, 0));
      }
      for (const auto& f : outbox_) frames.push_back(f);
      outbox_.clear();
    }
    for (const auto& f : frames)
      if (!send(f)) return false;
    return true;
  }

  void handle(const mcu::Frame& f, const ros::Time& received) {
    std::string err;
    if (f.type == mcu::RELEASE_DONE) {
      if (f.payload.size() != 3) {
        std::lock_guard<std::mutex> l(mutex_);
        ++undecodable_;
        return;
      }
      std::lock_guard<std::mutex> l(mutex_);
      releases_[f.payload[0]] = {f.payload[1], f.payload[2]};
      cv_.notify_all();
      return;
    }
    if (f.type == mcu::ERROR) {
      std::lock_guard<std::mutex> l(mutex_);
      ++device_errors_;
      last_error_ = "the MCU refused a frame (code " + std::to_string(f.payload.empty() ? 0 : f.payload[0]) + ")";
      return;
    }
    if (f.type != mcu::SENSORS) return;
    mcu::SensorFrame s;
    if (!mcu::decodeSensors(f, &s, &err)) {
      std::lock_guard<std::mutex> l(mutex_);
      ++undecodable_;
      last_error_ = "sensor frame: " + err;
      return;
    }
    std::unique_lock<std::mutex> l(mutex_);
    if (received.isZero()) {  // simulated time not running yet: no stamp can be given (nor a sync sample taken)
      ++no_clock_;
      return;
    }
    const ros::Time stamp(sync_.stamp(s.mcu_time_us, received.toSec()));
    last_data_ = Clock::now();
    ++frames_;
    const bool tripped = s.flags & mcu::WATCHDOG_TRIPPED;
    if (tripped && !tripped_) {
      ++trips_;
      NODELET_ERROR("mcu: the MCU's watchdog stopped the motors (no command for %u ms)%s", ident_.watchdog_ms,
                    o_.rearm_after_trip ? "; re-arming from rest" : "; ~rearm_after_trip is off: motors stay stopped");
    }
    // Re-arm attempts repeat (at most twice a second) until the MCU reports the trip cleared: the first ones may be
    // lost on the link that caused the trip.
    if (tripped && o_.rearm_after_trip && Clock::now() - last_rearm_ > std::chrono::milliseconds(500)) {
      rearm_pending_ = true;
      last_rearm_ = Clock::now();
    }
    tripped_ = tripped;
    if (have_last_ && static_cast<uint16_t>(last_.sequence + 1) != s.sequence)
      lost_frames_ += static_cast<uint16_t>(s.sequence - last_.sequence - 1);
    const double dt = have_last_ ? 1e-6 * static_cast<uint32_t>(s.mcu_time_us - last_.mcu_time_us) : 0.0;
    if (enc_pub_) {
      rescue_msgs::WheelEncodersPtr m(new rescue_msgs::WheelEncoders);
      m->header.stamp = stamp;
      m->header.frame_id = frame_;
      m->ticks_per_meter = ident_.ticks_per_meter;
      for (int w = 0; w < 4; ++w) {
        m->ticks[w] = s.ticks[w];
        m->wheel_stamps[w] = stamp;
        m->velocity[w] = dt > 0 && ident_.ticks_per_meter > 0
                             ? static_cast<int32_t>(static_cast<uint32_t>(s.ticks[w]) - static_cast<uint32_t>(last_.ticks[w])) /
                                   (dt * ident_.ticks_per_meter)
                             : 0.0;
      }
      enc_pub_.publish(m);
    }
    rescue_msgs::McuStatePtr st(new rescue_msgs::McuState);
    st->header.stamp = stamp;
    st->header.frame_id = frame_;
    st->battery_voltage = 1e-3f * s.battery_mv;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    st->front_flipper_angle = s.front_flipper_mrad == mcu::kAbsent ? nan : 1e-3f * s.front_flipper_mrad;
    st->rear_flipper_angle = s.rear_flipper_mrad == mcu::kAbsent ? nan : 1e-3f * s.rear_flipper_mrad;
    for (int k = 0; k < 4; ++k) st->touch_bits[k] = s.touch[k];
    st->laser_tilt_angle = 1e-3f * s.servo_mrad;
    st->tags_remaining = s.tags_remaining;
    st->motors_enabled = s.flags & mcu::MOTORS_ENABLED;
    st->watchdog_tripped = tripped;
    st->frames_dropped = static_cast<uint32_t>(parser_.stats().bad_crc + parser_.stats().bad_length + undecodable_);
    battery_ = st->battery_voltage;
    motors_enabled_ = st->motors_enabled;
    last_ = s;
    have_last_ = true;
    l.unlock();
    state_pub_.publish(st);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> l(mutex_);
    const auto& ps = parser_.stats();
    using S = diagnostic_msgs::DiagnosticStatus;
    if (!connected_) st.summary(S::ERROR, "not connected: " + last_error_);
    else if (have_last_ && (last_.flags & mcu::ESTOP_PRESSED)) st.summary(S::ERROR, "e-stop pressed: motors held");
    else if (tripped_) st.summary(S::ERROR, "watchdog tripped: motors stopped");
    else if (!motors_enabled_) st.summary(S::WARN, "motors held");
    else if (battery_ < o_.battery_low) st.summary(S::WARN, "battery low");
    else if (ps.bad_crc + ps.bad_length + undecodable_ > 0) st.summary(S::WARN, "running; corrupt frames dropped");
    else st.summary(S::OK, "running");
    st.add("port", o_.port);
    st.add("robot", o_.robot);
    st.add("battery (V)", battery_);
    st.add("sensor frames", frames_);
    st.add("sensor frames lost (sequence gaps)", lost_frames_);
    st.add("sensor frames dropped: no ROS time yet", no_clock_);
    st.add("frames dropped: bad CRC", ps.bad_crc);
    st.add("frames dropped: bad length", ps.bad_length);
    st.add("frames dropped: undecodable", undecodable_);
    st.add("commands refused by the MCU", device_errors_);
    st.add("commands ignored (non-finite)", bad_commands_);
    st.add("watchdog trips", trips_);
    st.add("re-arm attempts", rearms_);
    st.add("connections", connects_);
    st.add("connections lost", disconnects_);
    st.add("last error", last_error_);
  }

  McuDriverOptions o_;
  std::string agent_, frame_, last_error_;
  Backoff backoff_;
  SerialPort serial_;
  mcu::StreamParser parser_;
  mcu::Ident ident_;
  ClockSync sync_{100, 32, 1e-6};
  std::atomic<bool> running_{false}, connected_{false};
  Clock::time_point last_data_, cmd_at_, relays_at_, last_rearm_;
  double cmd_left_ = 0, cmd_right_ = 0;
  std::array<int, 4> relays_{};
  std::deque<mcu::Frame> outbox_;
  uint8_t next_release_id_ = 1;
  std::map<uint8_t, std::pair<uint8_t, uint8_t>> releases_;  // id -> (result, remaining)
  mcu::SensorFrame last_;
  bool have_last_ = false, tripped_ = false, rearm_pending_ = false, motors_enabled_ = false;
  float battery_ = 0;
  unsigned long no_clock_ = 0, frames_ = 0, lost_frames_ = 0, undecodable_ = 0, device_errors_ = 0, bad_commands_ = 0, trips_ = 0,
                rearms_ = 0, connects_ = 0, disconnects_ = 0;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::thread thread_;
  ros::Publisher enc_pub_, state_pub_;
  ros::Subscriber cmd_sub_, lurker_sub_, tilt_sub_;
  ros::ServiceServer release_srv_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer diag_timer_;
};

}  // namespace rescue_drivers

PLUGINLIB_EXPORT_CLASS(rescue_drivers::McuNodelet, nodelet::Nodelet)
