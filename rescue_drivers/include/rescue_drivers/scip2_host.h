// The host side of a Hokuyo URG-04LX over SCIP 2.0 (rescue_drivers/scip2.h): the handshake (QT, SCIP2.0, VV, PP,
// BM, then MD for a continuous stream) and the scans, with the sensor's clock synchronised to the host's; or, polled,
// one GD at a time at poll_rate (a tilting mount). Replies with a bad checksum or a wrong status are dropped and
// counted. A DeviceSession for SerialDeviceRunner; ROS-free.
#pragma once

#include <functional>
#include <mutex>
#include <string>

#include "rescue_drivers/scip2.h"
#include "rescue_drivers/serial_device.h"

namespace rescue_drivers {
namespace scip2 {

struct HostOptions {
  int cluster = 1;                        // steps merged per reading
  bool polled = false;                    // GD scans at poll_rate instead of the MD stream
  double poll_rate = 10.0;                // Hz
  double scan_timeout = 1.0;              // s without a scan before the sensor counts as gone
  int time_sync_window = 100;             // scans over which the least-delayed clock offset is taken
  bool device_clock_is_ros_time = false;  // an emulated sensor counts the host's time itself
};

// One scan as it left the sensor: its readings (mm or error codes), the sensor's geometry, and its host stamp.
struct Scan {
  ScanData data;
  SensorParameters params;
  double stamp = 0.0;  // s, host clock
};

struct HostStats {
  unsigned long scans = 0, bad_scans = 0, no_clock = 0, gd_unanswered = 0;
  ParserStats parser;
  std::string serial, firmware, last_error;
};

class HostSession : public DeviceSession {
 public:
  HostSession(const HostOptions& options, std::function<void(const Scan&)> on_scan);
  bool connect(ByteLink& link, std::string* error) override;
  void onBytes(const char* data, int n, double received) override;
  bool service(ByteLink& link, std::string* error) override;
  int readTimeoutMs() const override { return o_.polled ? 10 : 100; }
  Clock::time_point lastData() const override { return last_scan_; }
  double dataTimeout() const override { return o_.scan_timeout; }
  void goodbye(ByteLink& link) override;
  HostStats stats() const;
  const HostOptions& options() const { return o_; }

 private:
  bool request(ByteLink& link, const std::string& cmd, Response* out, double timeout_s, std::string* error);
  void handle(const Response& r, double received);

  HostOptions o_;
  std::function<void(const Scan&)> on_scan_;
  StreamParser parser_;
  SensorParameters params_;
  ClockSync sync_;
  Clock::time_point last_scan_, next_poll_, gd_sent_;
  bool gd_outstanding_ = false;
  mutable std::mutex mutex_;  // stats_ (read by diagnostics)
  HostStats stats_;
};

// REP 117 for a URG-04LX reading: a range below DMIN is an error code. 0 means nothing within range (+inf); the
// others (1-5 low intensity: glass, black; 6-19 other measurement errors) mean the reading failed (NaN).
float rangeOf(uint32_t reading_mm, int dmin_mm);

}  // namespace scip2
}  // namespace rescue_drivers
