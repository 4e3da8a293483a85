// The host side of the robots' microcontroller (CardS12; protocol rescue_drivers/mcu.h, doc/mcu_protocol.md): the
// handshake (HELLO -> IDENT, checked against the robot the driver was set up for), arming the motors from rest,
// drive commands at command_rate (the latest twist's side speeds, zero once it is older than cmd_vel_timeout; the
// Lurker's relays likewise), servo and tag-release requests, and the sensor frames stamped through the MCU's clock.
// The watchdog policy: the MCU stops every motor when commands stop arriving; a trip counts once the first command
// of the stack (a twist or relay command) has got through (before it the robot stands still, and a keep-alive held
// up while everything starts is not a fault), and the motors are re-armed from rest once commands flow again (repeated
// at most twice a second until the MCU reports the trip cleared). A DeviceSession for SerialDeviceRunner; the command
// setters and release() may be called from any thread. ROS-free.
#pragma once

#include <array>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>

#include "rescue_drivers/clock_sync.h"
#include "rescue_drivers/mcu.h"
#include "rescue_drivers/serial_device.h"

namespace rescue_drivers {
namespace mcu {

struct HostOptions {
  std::string robot = "zerg";             // zerg | lurker: checked against the MCU's IDENT
  double command_rate = 20.0;             // Hz of drive commands (must beat the MCU's watchdog)
  double cmd_vel_timeout = 0.5;           // s: an older twist (or relay command) counts as stop
  double track_width = 0.36;              // m, effective skid-steer track
  double max_speed = 1.0;                 // m/s per side; faster commands are scaled down keeping the turn radius
  double data_timeout = 0.5;              // s without a sensor frame before the MCU counts as gone
  double release_timeout = 3.0;           // s release() waits for the releaser
  bool rearm_after_trip = true;           // re-arm the motors (from rest) after a watchdog trip once commands flow
  int time_sync_window = 100;             // frames over which the least-delayed clock offset is taken
  bool device_clock_is_ros_time = false;  // an emulated MCU counts the host's time itself
};

struct HostStats {
  unsigned long frames = 0, lost_frames = 0, undecodable = 0, device_errors = 0, no_clock = 0, bad_commands = 0,
                trips = 0, rearms = 0;
  ParserStats parser;
  Ident ident;
  bool tripped = false, motors_enabled = false, estop = false, have_frame = false;
  double battery_v = 0.0;
  std::string last_error;
};

enum class Event { WATCHDOG_TRIPPED, COMMAND_RATE_TOO_SLOW };

class HostSession : public DeviceSession {
 public:
  // on_sensors: a sensor frame with its stamp (s, host clock) and the wheel speeds since the previous one (m/s,
  // 0 at the first); on_event: what the driver should report (a trip, a command rate slower than the watchdog).
  HostSession(
      const HostOptions& options,
      std::function<void(const SensorFrame&, double stamp, const std::array<double, 4>& wheel_speed)> on_sensors,
      std::function<void(Event)> on_event = nullptr);
  bool connect(ByteLink& link, std::string* error) override;
  void onBytes(const char* data, int n, double received) override;
  bool service(ByteLink& link, std::string* error) override;
  int readTimeoutMs() const override;
  Clock::time_point lastData() const override;
  double dataTimeout() const override { return o_.data_timeout; }
  void disconnected() override;

  // Commands (any thread). False if refused (non-finite).
  bool setTwist(double v, double omega);
  void setRelays(int left_track, int right_track, int front_flipper, int rear_flipper);
  bool setServo(double tilt_rad);
  struct Release {
    bool success = false;
    int remaining = 0;
    std::string message;
  };
  // Drops one tag and waits for the releaser's answer.
  Release release();
  HostStats stats() const;
  const HostOptions& options() const { return o_; }
  bool lurker() const { return o_.robot == "lurker"; }

 private:
  bool send(ByteLink& link, const Frame& f, std::string* error);
  void handle(const Frame& f, double received);

  HostOptions o_;
  std::function<void(const SensorFrame&, double, const std::array<double, 4>&)> on_sensors_;
  std::function<void(Event)> on_event_;
  StreamParser parser_;
  ClockSync sync_{100, 32, 1e-6};
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool connected_ = false;
  Clock::time_point last_data_, cmd_at_, relays_at_, last_rearm_, next_command_;
  double cmd_left_ = 0, cmd_right_ = 0;
  std::array<int, 4> relays_{};
  std::deque<Frame> outbox_;
  uint8_t next_release_id_ = 1;
  std::map<uint8_t, std::pair<uint8_t, uint8_t>> releases_;  // id -> (result, remaining)
  SensorFrame last_;
  bool rearm_pending_ = false, commanded_ = false;  // commanded_: a command of the stack has arrived
  HostStats stats_;
};

}  // namespace mcu
}  // namespace rescue_drivers
