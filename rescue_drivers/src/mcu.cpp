#include "rescue_drivers/mcu.h"

#include <algorithm>
#include <cmath>

#include <boost/crc.hpp>

namespace rescue_drivers {
namespace mcu {

uint16_t crc16(const uint8_t* data, size_t n) {
  boost::crc_optimal<16, 0x1021, 0xFFFF, 0, false, false> crc;  // CRC-16/CCITT-FALSE
  crc.process_bytes(data, n);
  return crc.checksum();
}

std::vector<uint8_t> encode(const Frame& f) {
  std::vector<uint8_t> b{kSync1, kSync2, static_cast<uint8_t>(1 + f.payload.size()), f.type};
  b.insert(b.end(), f.payload.begin(), f.payload.end());
  const uint16_t c = crc16(b.data() + 2, b.size() - 2);
  b.push_back(static_cast<uint8_t>(c >> 8));
  b.push_back(static_cast<uint8_t>(c & 0xFF));
  return b;
}

// next() drops junk as it scans and waits for at most one frame's bytes, so the buffer stays small as long as
// every feed() is followed by next() until it returns false.
void StreamParser::feed(const uint8_t* data, size_t n) { buffer_.insert(buffer_.end(), data, data + n); }

bool StreamParser::next(Frame* out) {
  for (;;) {
    size_t p = 0;
    while (p + 1 < buffer_.size() && !(buffer_[p] == kSync1 && buffer_[p + 1] == kSync2)) ++p;
    stats_.bytes_dropped += p;
    buffer_.erase(buffer_.begin(), buffer_.begin() + p);
    if (buffer_.size() < 3) return false;
    const size_t len = buffer_[2];
    if (len == 0 || len > kMaxPayload + 1) {  // not a frame: skip this sync and look for the next
      ++stats_.bad_length;
      stats_.bytes_dropped += 1;
      buffer_.erase(buffer_.begin());
      continue;
    }
    if (buffer_.size() < 3 + len + 2) return false;
    const uint16_t want = static_cast<uint16_t>(buffer_[3 + len] << 8 | buffer_[4 + len]);
    if (crc16(buffer_.data() + 2, 1 + len) != want) {
      ++stats_.bad_crc;
      stats_.bytes_dropped += 1;
      buffer_.erase(buffer_.begin());  // resynchronise on the next sync inside
      continue;
    }
    out->type = buffer_[3];
    out->payload.assign(buffer_.begin() + 4, buffer_.begin() + 3 + len);
    buffer_.erase(buffer_.begin(), buffer_.begin() + 3 + len + 2);
    ++stats_.frames;
    return true;
  }
}

namespace {
void put16(std::vector<uint8_t>& b, uint16_t v) { b.push_back(v >> 8), b.push_back(v & 0xFF); }
void put32(std::vector<uint8_t>& b, uint32_t v) { put16(b, v >> 16), put16(b, v & 0xFFFF); }
uint16_t get16(const uint8_t* p) { return static_cast<uint16_t>(p[0] << 8 | p[1]); }
uint32_t get32(const uint8_t* p) { return uint32_t(get16(p)) << 16 | get16(p + 2); }
int16_t toMilli(double v) {
  if (!std::isfinite(v)) return 0;
  return static_cast<int16_t>(std::lround(std::clamp(v * 1000.0, -32767.0, 32767.0)));
}
bool sized(const Frame& f, uint8_t type, size_t n, std::string* error) {
  if (f.type != type) {
    if (error) *error = "wrong frame type";
    return false;
  }
  if (f.payload.size() != n) {
    if (error) *error = "payload of " + std::to_string(f.payload.size()) + " bytes, expected " + std::to_string(n);
    return false;
  }
  return true;
}
constexpr size_t kSensorBytes = 40, kIdentBytes = 10;
}  // namespace

Frame encodeIdent(const Ident& i) {
  Frame f{IDENT, {i.version, static_cast<uint8_t>(i.robot)}};
  put16(f.payload, i.rate_hz);
  put16(f.payload, i.watchdog_ms);
  put32(f.payload, i.ticks_per_meter);
  return f;
}

bool decodeIdent(const Frame& f, Ident* out, std::string* error) {
  if (!sized(f, IDENT, kIdentBytes, error)) return false;
  const uint8_t* p = f.payload.data();
  if (p[1] != ZERG && p[1] != LURKER) {
    if (error) *error = "unknown robot type " + std::to_string(p[1]);
    return false;
  }
  out->version = p[0];
  out->robot = static_cast<Robot>(p[1]);
  out->rate_hz = get16(p + 2);
  out->watchdog_ms = get16(p + 4);
  out->ticks_per_meter = get32(p + 6);
  return true;
}

Frame encodeSensors(const SensorFrame& s) {
  Frame f{SENSORS, {}};
  put16(f.payload, s.sequence);
  put32(f.payload, s.mcu_time_us);
  for (int32_t t : s.ticks) put32(f.payload, static_cast<uint32_t>(t));
  put16(f.payload, s.battery_mv);
  put16(f.payload, static_cast<uint16_t>(s.front_flipper_mrad));
  put16(f.payload, static_cast<uint16_t>(s.rear_flipper_mrad));
  for (uint16_t t : s.touch) put16(f.payload, t);
  put16(f.payload, static_cast<uint16_t>(s.servo_mrad));
  f.payload.push_back(s.tags_remaining);
  f.payload.push_back(s.flags);
  return f;
}

bool decodeSensors(const Frame& f, SensorFrame* out, std::string* error) {
  if (!sized(f, SENSORS, kSensorBytes, error)) return false;
  const uint8_t* p = f.payload.data();
  SensorFrame s;
  s.sequence = get16(p);
  s.mcu_time_us = get32(p + 2);
  for (int w = 0; w < 4; ++w) s.ticks[w] = static_cast<int32_t>(get32(p + 6 + 4 * w));
  s.battery_mv = get16(p + 22);
  s.front_flipper_mrad = static_cast<int16_t>(get16(p + 24));
  s.rear_flipper_mrad = static_cast<int16_t>(get16(p + 26));
  for (int k = 0; k < 4; ++k) s.touch[k] = get16(p + 28 + 2 * k);
  s.servo_mrad = static_cast<int16_t>(get16(p + 36));
  s.tags_remaining = p[38];
  s.flags = p[39];
  if (s.flags & ~(MOTORS_ENABLED | WATCHDOG_TRIPPED | ESTOP_PRESSED)) {
    if (error) *error = "undefined status flags";
    return false;
  }
  *out = s;
  return true;
}

Frame driveWheels(double left_mps, double right_mps) {
  Frame f{DRIVE_WHEELS, {}};
  put16(f.payload, static_cast<uint16_t>(toMilli(left_mps)));
  put16(f.payload, static_cast<uint16_t>(toMilli(right_mps)));
  return f;
}

Frame driveRelays(int left_track, int right_track, int front_flipper, int rear_flipper) {
  auto sign = [](int v) { return static_cast<uint8_t>(static_cast<int8_t>(v > 0 ? 1 : v < 0 ? -1 : 0)); };
  return Frame{DRIVE_RELAYS, {sign(left_track), sign(right_track), sign(front_flipper), sign(rear_flipper)}};
}

Frame setServo(double tilt_rad) {
  Frame f{SET_SERVO, {}};
  put16(f.payload, static_cast<uint16_t>(toMilli(tilt_rad)));
  return f;
}

Frame releaseTag(uint8_t request_id) { return Frame{RELEASE_TAG, {request_id}}; }
Frame enable(bool on) { return Frame{ENABLE, {static_cast<uint8_t>(on ? 1 : 0)}}; }
Frame hello() { return Frame{HELLO, {}}; }

void sideSpeeds(double v, double omega, double track_m, double* left, double* right) {
  *left = v - 0.5 * omega * track_m;
  *right = v + 0.5 * omega * track_m;
}

void bodyTwist(double left, double right, double track_m, double* v, double* omega) {
  *v = 0.5 * (left + right);
  *omega = track_m > 0 ? (right - left) / track_m : 0.0;
}

std::array<int8_t, 4> Device::relays() const {
  if (!motorsEnabled()) return {0, 0, 0, 0};
  return relays_;
}

bool Device::update(double now) {
  if (tripped_ || !enabled_) return false;
  if (now - last_command_ > 1e-3 * ident_.watchdog_ms) {
    tripped_ = true;
    ++trips;
    return true;
  }
  return false;
}

std::vector<Frame> Device::handle(const Frame& c, double now) {
  auto error = [&](ErrorCode code) { return std::vector<Frame>{Frame{ERROR, {code, c.type}}}; };
  const size_t n = c.payload.size();
  const uint8_t* p = c.payload.data();
  switch (c.type) {
    case HELLO:
      if (n != 0) return error(BAD_LENGTH);
      last_command_ = now;
      return {encodeIdent(ident_)};
    case DRIVE_WHEELS:
      if (n != 4) return error(BAD_LENGTH);
      left_ = 1e-3 * static_cast<int16_t>(get16(p));
      right_ = 1e-3 * static_cast<int16_t>(get16(p + 2));
      break;
    case DRIVE_RELAYS:
      if (n != 4) return error(BAD_LENGTH);
      for (int k = 0; k < 4; ++k) relays_[k] = static_cast<int8_t>(std::clamp<int>(static_cast<int8_t>(p[k]), -1, 1));
      break;
    case SET_SERVO:
      if (n != 2) return error(BAD_LENGTH);
      servo_ = 1e-3 * static_cast<int16_t>(get16(p));
      break;
    case RELEASE_TAG:
      if (n != 1) return error(BAD_LENGTH);
      release_requests.push_back(p[0]);
      break;
    case ENABLE:
      if (n != 1) return error(BAD_LENGTH);
      enabled_ = p[0] != 0;
      if (enabled_) tripped_ = false;
      // Armed or held, the motors start from rest: a drive command from before the trip is not resumed.
      left_ = right_ = 0.0;
      relays_ = {0, 0, 0, 0};
      break;
    default: return error(UNKNOWN_TYPE);
  }
  last_command_ = now;
  ++commands;
  return {};
}

}  // namespace mcu
}  // namespace rescue_drivers
