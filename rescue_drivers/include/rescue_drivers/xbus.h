// Xsens Xbus (MTi, MTx, MTi-600): the frame (preamble 0xFA, bus id, message id, length with the 0xFF extended form,
// payload, checksum making the byte sum after the preamble 0 mod 256), a stream parser with resynchronisation, and
// the measurement payloads: MTData2 (data id, size, value groups, big endian) of newer devices and the legacy MTData
// of the MTi/MTx (layout set by the output mode and settings). ROS-free.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rescue_drivers {
namespace xbus {

constexpr uint8_t kPreamble = 0xFA, kBusMaster = 0xFF;
enum Mid : uint8_t {
  GO_TO_CONFIG = 0x30,
  GO_TO_MEASUREMENT = 0x10,
  REQ_DID = 0x00,
  SET_OUTPUT_MODE = 0xD0,
  SET_OUTPUT_SETTINGS = 0xD2,
  SET_OUTPUT_CONFIGURATION = 0xC0,
  MT_DATA = 0x32,
  MT_DATA2 = 0x36,
  ERROR = 0x42
};

struct Message {
  uint8_t bus = kBusMaster, mid = 0;
  std::vector<uint8_t> payload;
};
std::vector<uint8_t> encode(const Message& m);

struct ParserStats {
  unsigned long messages = 0, bad_checksum = 0, bytes_dropped = 0;
};
class StreamParser {
 public:
  void feed(const uint8_t* data, size_t n);
  bool next(Message* out);
  const ParserStats& stats() const { return stats_; }

 private:
  std::vector<uint8_t> buffer_;
  ParserStats stats_;
};

// One sample, whatever the device sent; flags say which parts are there.
struct Sample {
  bool has_quaternion = false, has_euler = false, has_acceleration = false, has_rate_of_turn = false,
       has_magnetic = false, has_counter = false, has_sample_time = false, has_status = false;
  std::array<double, 4> quaternion{};    // w, x, y, z (ENU unless the data id says otherwise)
  std::array<double, 3> euler_deg{};     // roll, pitch, yaw, degrees
  std::array<double, 3> acceleration{};  // m/s^2, sensor frame, gravity included
  std::array<double, 3> rate_of_turn{};  // rad/s
  std::array<double, 3> magnetic{};      // arbitrary units (normalised to the field at calibration)
  uint16_t counter = 0;
  uint32_t sample_time_fine = 0;  // 10 kHz ticks
  uint32_t status = 0;
  int unknown_groups = 0;  // data ids this decoder does not know (skipped)
};
// MTData2 payload. False (and *error) if a group overruns the payload or has a size that does not fit its id.
bool decodeMtData2(const std::vector<uint8_t>& payload, Sample* out, std::string* error);

// Legacy MTData of the MTi/MTx: output mode bit 1 calibrated data (acc, gyr, mag: 9 floats), bit 2 orientation;
// output settings bit 0 sample counter, bits 2-3 orientation form (0 quaternion, 1 Euler, 2 matrix).
bool decodeMtData(const std::vector<uint8_t>& payload, uint16_t output_mode, uint32_t output_settings, Sample* out,
                  std::string* error);

// The device side (emulator): an MTData2 payload with the parts the sample has (float32, ENU).
std::vector<uint8_t> encodeMtData2(const Sample& s);
// The device side of the legacy MTData in the layout `output_mode` / `output_settings` select (orientation from the
// sample's quaternion; matrix form not produced).
std::vector<uint8_t> encodeMtData(const Sample& s, uint16_t output_mode, uint32_t output_settings);

// Xsens Euler angles (roll, pitch, yaw in degrees; R = Rz(yaw) Ry(pitch) Rx(roll)) and quaternions (w, x, y, z).
std::array<double, 4> quaternionFromEuler(const std::array<double, 3>& euler_deg);
std::array<double, 3> eulerFromQuaternion(const std::array<double, 4>& q);
// The sample's orientation as a quaternion, from its quaternion or its Euler angles; false if it has neither.
bool orientation(const Sample& s, std::array<double, 4>* q);

constexpr uint8_t SET_PERIOD = 0x04;  // legacy MTi/MTx: sampling period in 1/115200 s

constexpr uint8_t SET_FILTER_PROFILE = 0x64;  // MTi-600 SetFilterProfile (legacy MTi/MTx: SetScenario, same MID)

// MTData2 output configuration for SetOutputConfiguration: (data id, rate Hz) pairs.
Message outputConfiguration(const std::vector<std::pair<uint16_t, uint16_t>>& items);

// The device side (emulator): acknowledges GoToConfig, SetOutputConfiguration, SetOutputMode, SetOutputSettings,
// SetPeriod, SetFilterProfile, ReqDID and GoToMeasurement (an ERROR 0x04 for anything else), and while measuring
// turns each sample into the MTData2 message, or the legacy MTData in the configured layout.
class Device {
 public:
  // The replies to one message from the host.
  std::vector<Message> handle(const Message& m);
  bool measuring() const { return measuring_; }
  bool legacy() const { return legacy_; }
  // The measurement message of a sample (its counter is the device's own); nothing unless measuring.
  std::optional<Message> measurement(Sample s);

 private:
  bool measuring_ = false, legacy_ = false;
  uint16_t legacy_mode_ = 0x0006;
  uint32_t legacy_settings_ = 0x1;
  uint16_t counter_ = 0;
};

}  // namespace xbus
}  // namespace rescue_drivers
