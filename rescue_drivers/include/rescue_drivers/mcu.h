// The robots' microcontroller (CardS12, HCS12): both sides of its serial line, ROS-free. The thesis gives no wire
// format, so the protocol is ours (rescue_drivers/doc/mcu_protocol.md): frames SYNC1 SYNC2 LEN TYPE PAYLOAD CRC16,
// LEN = 1 + payload bytes, CRC-16/CCITT-FALSE over LEN..PAYLOAD, every multi-byte field big endian (the S12's own
// order). The MCU streams a sensor frame at a fixed rate; the host sends drive commands at a fixed rate, and the
// MCU's watchdog stops every motor when no command arrived for its timeout and keeps them stopped until the host
// re-arms them.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rescue_drivers {
namespace mcu {

constexpr uint8_t kSync1 = 0xA5, kSync2 = 0x5A;
constexpr uint8_t kProtocolVersion = 1;
constexpr size_t kMaxPayload = 64;      // longer LEN bytes are garbage, not frames
constexpr int16_t kAbsent = INT16_MIN;  // an angle field of a device the robot does not have

enum Type : uint8_t {
  // host -> MCU
  HELLO = 0x01,         // ()                                   -> IDENT
  DRIVE_WHEELS = 0x10,  // int16 left, int16 right: side speeds, mm/s
  DRIVE_RELAYS = 0x11,  // int8 left track, right track, front flipper, rear flipper: -1, 0, +1
  SET_SERVO = 0x12,     // int16 laser tilt, mrad (positive = pitched down)
  RELEASE_TAG = 0x13,   // uint8 request id                      -> RELEASE_DONE
  ENABLE = 0x14,        // uint8 1 = arm the motors (clears a watchdog trip), 0 = hold them
  // MCU -> host
  IDENT = 0x81,         // uint8 version, uint8 robot, uint16 rate Hz, uint16 watchdog ms, uint32 ticks per m
  SENSORS = 0x82,       // see SensorFrame (40 bytes)
  RELEASE_DONE = 0x83,  // uint8 request id, uint8 result, uint8 tags remaining
  ERROR = 0x8F          // uint8 code, uint8 offending type
};
enum Robot : uint8_t { ZERG = 1, LURKER = 2 };
enum ReleaseResult : uint8_t { RELEASED = 0, MAGAZINE_EMPTY = 1, MOTORS_HELD = 2 };
enum ErrorCode : uint8_t { BAD_LENGTH = 1, UNKNOWN_TYPE = 2 };
enum Flags : uint8_t { MOTORS_ENABLED = 1, WATCHDOG_TRIPPED = 2, ESTOP_PRESSED = 4 };

struct Frame {
  uint8_t type = 0;
  std::vector<uint8_t> payload;
};
std::vector<uint8_t> encode(const Frame& f);
uint16_t crc16(const uint8_t* data, size_t n);  // CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF)

struct ParserStats {
  unsigned long frames = 0, bad_crc = 0, bad_length = 0, bytes_dropped = 0;
};
// Finds frames in a byte stream; a corrupt frame or junk costs only the bytes up to the next SYNC1 SYNC2 that
// starts a valid frame.
class StreamParser {
 public:
  void feed(const uint8_t* data, size_t n);
  bool next(Frame* out);
  const ParserStats& stats() const { return stats_; }
  void clear() { buffer_.clear(); }

 private:
  std::vector<uint8_t> buffer_;
  ParserStats stats_;
};

struct Ident {
  uint8_t version = kProtocolVersion;
  Robot robot = ZERG;
  uint16_t rate_hz = 50;
  uint16_t watchdog_ms = 300;
  uint32_t ticks_per_meter = 20000;
};

// One SENSORS frame: what the MCU latched at `mcu_time_us` (its free-running 32-bit microsecond counter).
struct SensorFrame {
  uint16_t sequence = 0;
  uint32_t mcu_time_us = 0;
  std::array<int32_t, 4> ticks{};  // wheel encoders LF, RF, LR, RR (Zerg; 0 on the Lurker)
  uint16_t battery_mv = 0;
  int16_t front_flipper_mrad = kAbsent;  // potentiometers (Lurker)
  int16_t rear_flipper_mrad = kAbsent;
  std::array<uint16_t, 4> touch{};  // touch sensor bits per flipper side (Lurker)
  int16_t servo_mrad = 0;           // laser tilt
  uint8_t tags_remaining = 0;
  uint8_t flags = 0;  // Flags
};

Frame encodeIdent(const Ident& i);
bool decodeIdent(const Frame& f, Ident* out, std::string* error);
Frame encodeSensors(const SensorFrame& s);
bool decodeSensors(const Frame& f, SensorFrame* out, std::string* error);

// Host commands.
Frame driveWheels(double left_mps, double right_mps);  // clamped to +-32.767 m/s
Frame driveRelays(int left_track, int right_track, int front_flipper, int rear_flipper);
Frame setServo(double tilt_rad);
Frame releaseTag(uint8_t request_id);
Frame enable(bool on);
Frame hello();

// Skid steering: the side speeds (m/s) of a body twist and back; `track_m` is the effective track width.
void sideSpeeds(double v, double omega, double track_m, double* left, double* right);
void bodyTwist(double left, double right, double track_m, double* v, double* omega);

// The MCU's side (emulator): what it has been told, the watchdog, and the replies. Times in seconds of any clock.
class Device {
 public:
  explicit Device(const Ident& ident) : ident_(ident) {}
  // Handles one command frame at time `now`: the reply frames (IDENT, ERROR; RELEASE_DONE is the caller's, since a
  // release takes time: see release_requests).
  std::vector<Frame> handle(const Frame& command, double now);
  // Checks the watchdog; true when it has just tripped (motors stopped).
  bool update(double now);

  const Ident& ident() const { return ident_; }
  bool motorsEnabled() const { return enabled_ && !tripped_; }
  bool tripped() const { return tripped_; }
  // The commands in force (zero while the motors are held).
  double leftSpeed() const { return motorsEnabled() ? left_ : 0.0; }
  double rightSpeed() const { return motorsEnabled() ? right_ : 0.0; }
  std::array<int8_t, 4> relays() const;  // left, right, front flipper, rear flipper
  double servoRad() const { return servo_; }
  std::vector<uint8_t> release_requests;  // request ids of RELEASE_TAG frames not yet answered
  unsigned long commands = 0, trips = 0;

 private:
  Ident ident_;
  double left_ = 0, right_ = 0, servo_ = 0, last_command_ = -1e300;
  std::array<int8_t, 4> relays_{};
  bool enabled_ = false, tripped_ = false;  // held at power-up until the host arms them
};

}  // namespace mcu
}  // namespace rescue_drivers
