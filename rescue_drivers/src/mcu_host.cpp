#include "rescue_drivers/mcu_host.h"

#include <algorithm>
#include <cmath>

namespace rescue_drivers {
namespace mcu {

HostSession::HostSession(const HostOptions& options,
                         std::function<void(const SensorFrame&, double, const std::array<double, 4>&)> on_sensors,
                         std::function<void(Event)> on_event)
    : o_(options), on_sensors_(std::move(on_sensors)), on_event_(std::move(on_event)) {
  if (!(o_.command_rate > 0)) o_.command_rate = 20.0;
  sync_ = ClockSync(static_cast<size_t>(std::max(1, o_.time_sync_window)), 32, 1e-6);
  sync_.setSameClock(o_.device_clock_is_ros_time);
}

HostStats HostSession::stats() const {
  std::lock_guard<std::mutex> l(mutex_);
  return stats_;
}

DeviceSession::Clock::time_point HostSession::lastData() const {
  std::lock_guard<std::mutex> l(mutex_);
  return last_data_;
}

int HostSession::readTimeoutMs() const {
  std::lock_guard<std::mutex> l(mutex_);
  const long ms = std::chrono::duration_cast<std::chrono::milliseconds>(next_command_ - Clock::now()).count();
  return static_cast<int>(std::clamp<long>(ms, 1, 20));
}

bool HostSession::send(ByteLink& link, const Frame& f, std::string* error) {
  const auto b = encode(f);
  if (!link.write(std::string(b.begin(), b.end()), error)) {
    *error = "write: " + *error;
    return false;
  }
  return true;
}

bool HostSession::connect(ByteLink& link, std::string* error) {
  link.flushInput();
  parser_.clear();
  if (!send(link, hello(), error)) return false;
  const auto until = Clock::now() + std::chrono::milliseconds(1000);
  char buf[512];
  while (Clock::now() < until) {
    const int n = link.read(buf, sizeof buf, 20, error);
    if (n < 0) return false;
    parser_.feed(reinterpret_cast<const uint8_t*>(buf), n);
    Frame f;
    while (parser_.next(&f)) {
      if (f.type != IDENT) continue;  // sensor frames of a running MCU before the reply
      Ident id;
      if (!decodeIdent(f, &id, error)) return (*error = "IDENT: " + *error), false;
      if (id.version != kProtocolVersion)
        return (*error = "MCU speaks protocol version " + std::to_string(id.version)), false;
      if ((id.robot == LURKER) != lurker())
        return (*error = std::string("the MCU is a ") + (id.robot == LURKER ? "Lurker's" : "Zerg's") + ", ~robot is " +
                         o_.robot),
               false;
      if (1000.0 / o_.command_rate >= id.watchdog_ms && on_event_) on_event_(Event::COMMAND_RATE_TOO_SLOW);
      // Arm the motors from rest.
      if (!send(link, driveWheels(0, 0), error) || !send(link, enable(true), error)) return false;
      std::lock_guard<std::mutex> l(mutex_);
      stats_.ident = id;
      stats_.have_frame = false;
      rearm_pending_ = false;
      connected_ = true;
      sync_.reset();
      last_data_ = Clock::now();
      next_command_ = Clock::now();
      return true;
    }
  }
  *error = "no IDENT reply to HELLO";
  return false;
}

void HostSession::disconnected() {
  std::lock_guard<std::mutex> l(mutex_);
  connected_ = false;
  cv_.notify_all();  // a waiting release() fails now
}

bool HostSession::setTwist(double v, double omega) {
  std::lock_guard<std::mutex> l(mutex_);
  if (!std::isfinite(v) || !std::isfinite(omega)) {
    ++stats_.bad_commands;
    stats_.last_error = "non-finite twist ignored";
    return false;
  }
  double left, right;
  sideSpeeds(v, omega, o_.track_width, &left, &right);
  const double peak = std::max(std::abs(left), std::abs(right));
  if (peak > o_.max_speed) left *= o_.max_speed / peak, right *= o_.max_speed / peak;
  cmd_left_ = left, cmd_right_ = right;
  cmd_at_ = Clock::now();
  commanded_ = true;
  return true;
}

void HostSession::setRelays(int left_track, int right_track, int front_flipper, int rear_flipper) {
  std::lock_guard<std::mutex> l(mutex_);
  relays_ = {left_track, right_track, front_flipper, rear_flipper};
  relays_at_ = Clock::now();
  commanded_ = true;
}

bool HostSession::setServo(double tilt_rad) {
  std::lock_guard<std::mutex> l(mutex_);
  if (!std::isfinite(tilt_rad)) {
    ++stats_.bad_commands;
    stats_.last_error = "non-finite laser tilt ignored";
    return false;
  }
  outbox_.push_back(mcu::setServo(tilt_rad));
  return true;
}

HostSession::Release HostSession::release() {
  Release r;
  std::unique_lock<std::mutex> l(mutex_);
  if (!connected_) {
    r.message = "MCU not connected";
    return r;
  }
  const uint8_t id = next_release_id_++;
  outbox_.push_back(releaseTag(id));
  const bool answered = cv_.wait_for(l, std::chrono::duration<double>(o_.release_timeout),
                                     [&] { return !connected_ || releases_.count(id); });
  if (!answered || !releases_.count(id)) {
    r.message = connected_ ? "the releaser did not answer within " + std::to_string(o_.release_timeout) + " s"
                           : "MCU not connected";
    return r;
  }
  const auto res = releases_[id];
  releases_.erase(id);
  r.success = res.first == RELEASED;
  r.remaining = res.second;
  r.message = res.first == RELEASED         ? ""
              : res.first == MAGAZINE_EMPTY ? "the releaser is empty"
                                            : "the motors are held (e-stop or watchdog)";
  return r;
}

bool HostSession::service(ByteLink& link, std::string* error) {
  std::vector<Frame> frames;
  {
    std::lock_guard<std::mutex> l(mutex_);
    const auto now = Clock::now();
    if (now < next_command_) return true;
    next_command_ =
        now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o_.command_rate));
    const auto stale = std::chrono::duration<double>(o_.cmd_vel_timeout);
    if (rearm_pending_) {
      // After a watchdog trip: once commands flow again, stop first, then arm (the MCU starts from rest anyway).
      frames.push_back(driveWheels(0, 0));
      frames.push_back(enable(true));
      rearm_pending_ = false;
      ++stats_.rearms;
    }
    frames.push_back(now - cmd_at_ < stale ? driveWheels(cmd_left_, cmd_right_) : driveWheels(0, 0));
    if (lurker())
      frames.push_back(now - relays_at_ < stale ? driveRelays(relays_[0], relays_[1], relays_[2], relays_[3])
                                                : driveRelays(0, 0, 0, 0));
    for (const auto& f : outbox_) frames.push_back(f);
    outbox_.clear();
  }
  for (const auto& f : frames)
    if (!send(link, f, error)) return false;
  return true;
}

void HostSession::onBytes(const char* data, int n, double received) {
  parser_.feed(reinterpret_cast<const uint8_t*>(data), n);
  Frame f;
  while (parser_.next(&f)) handle(f, received);
  std::lock_guard<std::mutex> l(mutex_);
  stats_.parser = parser_.stats();
}

void HostSession::handle(const Frame& f, double received) {
  std::string err;
  if (f.type == RELEASE_DONE) {
    std::lock_guard<std::mutex> l(mutex_);
    if (f.payload.size() != 3) {
      ++stats_.undecodable;
      return;
    }
    releases_[f.payload[0]] = {f.payload[1], f.payload[2]};
    cv_.notify_all();
    return;
  }
  if (f.type == ERROR) {
    std::lock_guard<std::mutex> l(mutex_);
    ++stats_.device_errors;
    stats_.last_error = "the MCU refused a frame (code " + std::to_string(f.payload.empty() ? 0 : f.payload[0]) + ")";
    return;
  }
  if (f.type != SENSORS) return;
  SensorFrame s;
  if (!decodeSensors(f, &s, &err)) {
    std::lock_guard<std::mutex> l(mutex_);
    ++stats_.undecodable;
    stats_.last_error = "sensor frame: " + err;
    return;
  }
  std::array<double, 4> speed{};
  double stamp;
  bool trip_event = false;
  {
    std::lock_guard<std::mutex> l(mutex_);
    if (received <= 0.0) {  // simulated time not running yet: no stamp can be given (nor a sync sample taken)
      ++stats_.no_clock;
      return;
    }
    stamp = sync_.stamp(s.mcu_time_us, received);
    last_data_ = Clock::now();
    ++stats_.frames;
    const bool tripped = s.flags & WATCHDOG_TRIPPED;
    // Before the first command of the stack (a twist or relay command) got through, the motors stand still
    // anyway: a trip then (the keep-alive held up on a loaded machine while everything starts) is re-armed quietly.
    // After it, a trip stopped a robot that was being driven: a fault to report.
    if (tripped && !stats_.tripped && commanded_) {
      ++stats_.trips;
      trip_event = true;
    }
    // Re-arm attempts repeat (at most twice a second) until the MCU reports the trip cleared: the first ones may be
    // lost on the link that caused the trip.
    if (tripped && o_.rearm_after_trip && Clock::now() - last_rearm_ > std::chrono::milliseconds(500)) {
      rearm_pending_ = true;
      last_rearm_ = Clock::now();
    }
    stats_.tripped = tripped;
    if (stats_.have_frame && static_cast<uint16_t>(last_.sequence + 1) != s.sequence)
      stats_.lost_frames += static_cast<uint16_t>(s.sequence - last_.sequence - 1);
    const double dt = stats_.have_frame ? 1e-6 * static_cast<uint32_t>(s.mcu_time_us - last_.mcu_time_us) : 0.0;
    const uint32_t tpm = stats_.ident.ticks_per_meter;
    for (int w = 0; w < 4; ++w)
      speed[w] = dt > 0 && tpm > 0
                     ? static_cast<int32_t>(static_cast<uint32_t>(s.ticks[w]) - static_cast<uint32_t>(last_.ticks[w])) /
                           (dt * tpm)
                     : 0.0;
    stats_.battery_v = 1e-3 * s.battery_mv;
    stats_.motors_enabled = s.flags & MOTORS_ENABLED;
    stats_.estop = s.flags & ESTOP_PRESSED;
    last_ = s;
    stats_.have_frame = true;
  }
  if (trip_event && on_event_) on_event_(Event::WATCHDOG_TRIPPED);
  on_sensors_(s, stamp, speed);
}

}  // namespace mcu
}  // namespace rescue_drivers
