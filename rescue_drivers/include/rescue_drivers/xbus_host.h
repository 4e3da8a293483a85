// The host side of an Xsens MTi/MTx/MTi-600 over Xbus (rescue_drivers/xbus.h): GoToConfig, then for newer devices
// the MTData2 output configuration (orientation quaternion, calibrated acceleration, rate of turn, magnetic field,
// packet counter, sample time at `rate`), or for the thesis's MTi/MTx the legacy output mode, settings and period;
// an optional filter profile; GoToMeasurement; then the samples, stamped from the device's sample time synchronised
// to the host's when it sends one. Frames with a bad checksum, undecodable samples and orientations that are no unit
// quaternion are dropped and counted. A DeviceSession for SerialDeviceRunner; ROS-free.
#pragma once

#include <functional>
#include <mutex>
#include <string>

#include "rescue_drivers/clock_sync.h"
#include "rescue_drivers/serial_device.h"
#include "rescue_drivers/xbus.h"

namespace rescue_drivers {
namespace xbus {

struct HostOptions {
  std::string message_format = "mtdata2";  // mtdata2 | mtdata_quaternion | mtdata_euler (legacy MTi/MTx)
  int rate = 100;                          // Hz
  int filter_profile = 0;                  // the device's filter profile / scenario id; 0: leave as is
  double data_timeout = 0.5;               // s without a sample before the device counts as gone
  int time_sync_window = 100;              // samples over which the least-delayed clock offset is taken
  bool device_clock_is_ros_time = false;   // an emulated device counts the host's time itself
};

struct HostStats {
  unsigned long samples = 0, no_clock = 0, lost_samples = 0, bad_samples = 0, device_errors = 0;
  ParserStats parser;
  std::string last_error;
};

class HostSession : public DeviceSession {
 public:
  // on_sample: a good sample (unit quaternion) and its stamp (s, host clock).
  HostSession(const HostOptions& options, std::function<void(const Sample&, double stamp)> on_sample);
  bool connect(ByteLink& link, std::string* error) override;
  void onBytes(const char* data, int n, double received) override;
  int readTimeoutMs() const override { return 50; }
  Clock::time_point lastData() const override { return last_data_; }
  double dataTimeout() const override { return o_.data_timeout; }
  HostStats stats() const;
  bool legacy() const { return legacy_; }

  static constexpr uint16_t kLegacyMode = 0x0006;  // legacy output mode: calibrated data + orientation

 private:
  bool request(ByteLink& link, const Message& m, double timeout_s, std::string* error);
  void handle(const Message& m, double received);

  HostOptions o_;
  std::function<void(const Sample&, double)> on_sample_;
  bool legacy_ = false;
  uint32_t legacy_settings_ = 0x1;
  StreamParser parser_;
  ClockSync sync_{100, 32, 1e-4};
  Clock::time_point last_data_;
  uint16_t last_counter_ = 0;
  bool have_counter_ = false;
  mutable std::mutex mutex_;
  HostStats stats_;
};

}  // namespace xbus
}  // namespace rescue_drivers
