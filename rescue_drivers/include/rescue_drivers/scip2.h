// Hokuyo SCIP 2.0 (URG-04LX and kin), both sides of the wire, ROS-free: line checksums, 2/3/4-character encoding,
// a stream parser that cuts the byte stream into responses (blank-line terminated), checks every line's checksum and
// resynchronises after garbage, decoders for parameter replies (VV, PP, II) and range data (GD, MD), and the device
// side used by the emulator. Protocol: Hokuyo "URG Series Communication Protocol Specification SCIP 2.0".
#pragma once

#include "rescue_drivers/clock_sync.h"

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rescue_drivers {
namespace scip2 {

// SCIP checksum of a line's data: (sum of bytes & 0x3F) + 0x30.
char checksum(const std::string& data);
// Big-endian 6-bit characters (value + 0x30), `chars` of them (2, 3 or 4).
std::string encode(uint32_t value, int chars);
// False if a character lies outside 0x30..0x6F.
bool decode(const char* p, int chars, uint32_t* out);

// A complete reply: the echoed command, the status (two characters; "00" ok, "99" a scan of MD/MS follows, others
// errors), and the payload lines without their checksums.
struct Response {
  std::string echo;
  std::string status;
  std::vector<std::string> lines;
};

struct ParserStats {
  unsigned long responses = 0;
  unsigned long bad_checksum = 0;   // responses dropped for a line whose checksum did not match
  unsigned long malformed = 0;      // responses dropped as not SCIP (no status line, bad echo)
  unsigned long bytes_dropped = 0;  // bytes discarded (garbage, dropped responses, overflow)
};

// Byte stream -> responses. Feed what the serial port gives; take complete responses out with next().
class StreamParser {
 public:
  explicit StreamParser(size_t max_buffer = 1 << 16) : max_buffer_(max_buffer) {}
  void feed(const char* data, size_t n);
  // The next valid response, if one is complete; invalid ones are dropped (counted) on the way.
  bool next(Response* out);
  const ParserStats& stats() const { return stats_; }
  void clear() { buffer_.clear(); }

 private:
  std::string buffer_;
  size_t max_buffer_;
  ParserStats stats_;
};

// Parameter replies ("KEY:value;sum" lines of VV, PP, II).
std::map<std::string, std::string> decodeParameters(const Response& r);

struct SensorParameters {
  int amin = 44, amax = 725, afrt = 384, ares = 1024;  // steps: first, last, front; steps per turn
  int dmin = 20, dmax = 5600;                          // mm
  int scan_rpm = 600;
  std::string model, serial;
};
// From a PP reply (and VV for the serial); false if a needed key is missing or not a number.
bool sensorParameters(const Response& pp, SensorParameters* out);

struct ScanData {
  uint32_t timestamp = 0;        // ms, the sensor's 24-bit clock
  std::vector<uint32_t> ranges;  // mm, one per (clustered) step; below dmin: an error code
  int start_step = 0, end_step = 0, cluster = 1;
  int remaining_scans = 0;  // MD: scans still to come (0: continuous or last)
};
// GD/GS/MD/MS replies: the echo gives the steps and the encoding (D: 3 characters, S: 2). False (and *error) on a
// short, long or undecodable block.
bool decodeScan(const Response& r, ScanData* out, std::string* error);

// Commands.
std::string mdCommand(int start, int end, int cluster, int interval, int scans, bool three_char = true);
std::string gdCommand(int start, int end, int cluster, bool three_char = true);

// The device side (emulator): answers one command line (without its LF) with the full reply bytes; MD keeps the
// laser streaming, and scanReply() then produces each scan's reply.
class Device {
 public:
  explicit Device(const SensorParameters& p = SensorParameters()) : p_(p) {}
  std::string handle(const std::string& command);
  bool streaming() const { return md_active_; }
  // The reply of one MD scan with these ranges (mm, amin..amax) at the sensor's clock `timestamp_ms`.
  std::string scanReply(const std::vector<uint32_t>& ranges, uint32_t timestamp_ms);
  bool laserOn() const { return laser_on_; }

 private:
  std::string reply(const std::string& echo, const std::string& status, const std::vector<std::string>& lines) const;
  std::string rangeBlock(const std::vector<uint32_t>& ranges, int start, int end, int cluster, int chars,
                         uint32_t timestamp_ms) const;
  SensorParameters p_;
  bool laser_on_ = false, md_active_ = false;
  std::string md_echo_;
  int md_start_ = 0, md_end_ = 0, md_cluster_ = 1, md_chars_ = 3, md_remaining_ = 0, md_skip_ = 0, md_count_ = 0;
  bool md_continuous_ = false;

 public:
  std::vector<uint32_t> last_ranges;  // for GD: the latest scan the emulator was fed
  uint32_t clock_ms = 0;
};

// The sensor's 24-bit millisecond clock against the host's (rescue_drivers/clock_sync.h).
struct ClockSync : rescue_drivers::ClockSync {
  explicit ClockSync(size_t window = 100) : rescue_drivers::ClockSync(window, 24, 1e-3) {}
};

}  // namespace scip2
}  // namespace rescue_drivers
