#include "rescue_drivers/scip2.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>

namespace rescue_drivers {
namespace scip2 {

char checksum(const std::string& data) {
  unsigned sum = 0;
  for (unsigned char c : data) sum += c;
  return static_cast<char>((sum & 0x3F) + 0x30);
}

std::string encode(uint32_t value, int chars) {
  std::string s(chars, '0');
  for (int i = chars - 1; i >= 0; --i, value >>= 6) s[i] = static_cast<char>((value & 0x3F) + 0x30);
  return s;
}

bool decode(const char* p, int chars, uint32_t* out) {
  uint32_t v = 0;
  for (int i = 0; i < chars; ++i) {
    const unsigned char c = static_cast<unsigned char>(p[i]);
    if (c < 0x30 || c > 0x6F) return false;
    v = (v << 6) | (c - 0x30);
  }
  *out = v;
  return true;
}

namespace {

// A line with its checksum as the last character: over all bytes before it, or, for "KEY:value;" parameter
// lines, over those before the ';'.
bool lineOk(const std::string& line, std::string* data) {
  if (line.size() < 2) return false;
  const char sum = line.back();
  std::string d = line.substr(0, line.size() - 1);
  if (checksum(d) == sum) {
    *data = d;
    return true;
  }
  if (!d.empty() && d.back() == ';' && checksum(d.substr(0, d.size() - 1)) == sum) {
    *data = d.substr(0, d.size() - 1);
    return true;
  }
  return false;
}

std::vector<std::string> splitLines(const std::string& s) {
  std::vector<std::string> out;
  size_t a = 0;
  while (a <= s.size()) {
    size_t b = s.find('\n', a);
    if (b == std::string::npos) b = s.size();
    out.push_back(s.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

bool isCommandEcho(const std::string& e) {
  if (e.size() < 2 || !std::isupper(static_cast<unsigned char>(e[0])) ||
      !std::isupper(static_cast<unsigned char>(e[1])))
    return false;
  for (unsigned char c : e)
    if (c < 0x20 || c > 0x7E) return false;
  return true;
}

}  // namespace

void StreamParser::feed(const char* data, size_t n) {
  buffer_.append(data, n);
  if (buffer_.size() > max_buffer_) {
    // Nothing complete in a long stretch: a device talking nonsense. Keep the newest bytes only.
    const size_t drop = buffer_.size() - max_buffer_ / 2;
    buffer_.erase(0, drop);
    stats_.bytes_dropped += drop;
  }
}

bool StreamParser::next(Response* out) {
  for (;;) {
    // CR LF and lone CR are folded to LF first (some adapters add CR).
    const size_t end = buffer_.find("\n\n");
    if (end == std::string::npos) return false;
    std::string chunk = buffer_.substr(0, end);
    buffer_.erase(0, end + 2);
    chunk.erase(std::remove(chunk.begin(), chunk.end(), '\r'), chunk.end());
    std::vector<std::string> lines = splitLines(chunk);
    // Resynchronise: garbage in front of the echo; take the last line pair that reads as echo + valid status.
    size_t first = lines.size();
    for (size_t i = 0; i + 1 < lines.size(); ++i) {
      std::string echo = lines[i], st;
      // Garbage glued to the front of the echo: the echo starts at the first pair of capital letters.
      size_t p = 0;
      while (p + 1 < echo.size() && !(std::isupper(static_cast<unsigned char>(echo[p])) &&
                                      std::isupper(static_cast<unsigned char>(echo[p + 1]))))
        ++p;
      echo = echo.substr(p);
      // The status is two characters and its checksum: a parameter line's "X;S" form (checksum before the ';')
      // would pass lineOk with a one-character status (found by fuzzing).
      if (isCommandEcho(echo) && lines[i + 1].size() == 3 && lineOk(lines[i + 1], &st) && st.size() == 2) {
        first = i;
        lines[i] = echo;
        break;
      }
    }
    if (first == lines.size()) {
      ++stats_.malformed;
      stats_.bytes_dropped += chunk.size() + 2;
      continue;
    }
    Response r;
    r.echo = lines[first];
    lineOk(lines[first + 1], &r.status);
    bool ok = true;
    for (size_t i = first + 2; i < lines.size() && ok; ++i) {
      std::string d;
      ok = lineOk(lines[i], &d);
      r.lines.push_back(d);
    }
    if (!ok) {
      ++stats_.bad_checksum;
      stats_.bytes_dropped += chunk.size() + 2;
      continue;
    }
    ++stats_.responses;
    *out = std::move(r);
    return true;
  }
}

std::map<std::string, std::string> decodeParameters(const Response& r) {
  std::map<std::string, std::string> m;
  for (const auto& l : r.lines) {
    const size_t c = l.find(':');
    if (c == std::string::npos) continue;
    std::string v = l.substr(c + 1);
    if (!v.empty() && v.back() == ';') v.pop_back();
    m[l.substr(0, c)] = v;
  }
  return m;
}

bool sensorParameters(const Response& pp, SensorParameters* out) {
  const auto m = decodeParameters(pp);
  auto num = [&](const char* k, int* v) {
    auto it = m.find(k);
    if (it == m.end() || it->second.empty()) return false;
    char* e = nullptr;
    const long x = std::strtol(it->second.c_str(), &e, 10);
    if (e == it->second.c_str()) return false;
    *v = static_cast<int>(x);
    return true;
  };
  SensorParameters p = *out;
  if (!num("AMIN", &p.amin) || !num("AMAX", &p.amax) || !num("AFRT", &p.afrt) || !num("ARES", &p.ares) ||
      !num("DMIN", &p.dmin) || !num("DMAX", &p.dmax))
    return false;
  num("SCAN", &p.scan_rpm);
  if (m.count("MODL")) p.model = m.at("MODL");
  if (p.ares <= 0 || p.amax < p.amin) return false;
  *out = p;
  return true;
}

bool decodeScan(const Response& r, ScanData* out, std::string* error) {
  auto fail = [&](const std::string& e) {
    if (error) *error = e;
    return false;
  };
  const std::string& e = r.echo;
  if (e.size() < 12) return fail("echo too short for a range command: " + e);
  const std::string cmd = e.substr(0, 2);
  int chars;
  if (cmd == "GD" || cmd == "MD")
    chars = 3;
  else if (cmd == "GS" || cmd == "MS")
    chars = 2;
  else
    return fail("not a range reply: " + cmd);
  if (!(r.status == "00" || r.status == "99")) return fail("status " + r.status);
  const std::string digits = e.substr(2, 10);
  if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return fail("echo steps not decimal: " + e);
  ScanData s;
  s.start_step = std::atoi(e.substr(2, 4).c_str());
  s.end_step = std::atoi(e.substr(6, 4).c_str());
  s.cluster = std::max(1, std::atoi(e.substr(10, 2).c_str()));
  if ((cmd == "MD" || cmd == "MS") && e.size() >= 15) s.remaining_scans = std::atoi(e.substr(13, 2).c_str());
  if (s.end_step < s.start_step) return fail("end step before start step");
  if (r.lines.empty() || r.lines[0].size() != 4) return fail("no timestamp");
  if (!decode(r.lines[0].data(), 4, &s.timestamp)) return fail("bad timestamp");
  std::string block;
  for (size_t i = 1; i < r.lines.size(); ++i) block += r.lines[i];
  const int n = (s.end_step - s.start_step) / s.cluster + 1;
  if (static_cast<int>(block.size()) != n * chars)
    return fail("range block of " + std::to_string(block.size()) + " bytes, expected " + std::to_string(n * chars));
  s.ranges.resize(n);
  for (int i = 0; i < n; ++i)
    if (!decode(block.data() + i * chars, chars, &s.ranges[i])) return fail("bad range character");
  *out = std::move(s);
  return true;
}

namespace {
std::string fourDigits(int v) {
  char b[8];
  std::snprintf(b, sizeof b, "%04d", std::clamp(v, 0, 9999));
  return b;
}
std::string twoDigits(int v) {
  char b[4];
  std::snprintf(b, sizeof b, "%02d", std::clamp(v, 0, 99));
  return b;
}
}  // namespace

std::string mdCommand(int start, int end, int cluster, int interval, int scans, bool three_char) {
  return std::string(three_char ? "MD" : "MS") + fourDigits(start) + fourDigits(end) + twoDigits(cluster) +
         std::to_string(std::clamp(interval, 0, 9)) + twoDigits(scans) + "\n";
}

std::string gdCommand(int start, int end, int cluster, bool three_char) {
  return std::string(three_char ? "GD" : "GS") + fourDigits(start) + fourDigits(end) + twoDigits(cluster) + "\n";
}

std::string Device::reply(const std::string& echo, const std::string& status,
                          const std::vector<std::string>& lines) const {
  std::string s = echo + "\n" + status + checksum(status) + "\n";
  // Parameter lines "KEY:value;" are summed without their ';' (as the device does).
  for (const auto& l : lines) s += l + checksum(!l.empty() && l.back() == ';' ? l.substr(0, l.size() - 1) : l) + "\n";
  return s + "\n";
}

std::string Device::rangeBlock(const std::vector<uint32_t>& ranges, int start, int end, int cluster, int chars,
                               uint32_t timestamp_ms) const {
  std::string data;
  for (int step = start; step <= end; step += cluster) {
    // A cluster reads its smallest valid range; with none valid, its first step's error code.
    uint32_t v = 0;
    bool valid = false;
    for (int k = step; k < std::min(end + 1, step + cluster); ++k) {
      const int i = k - p_.amin;
      const uint32_t r = (i >= 0 && i < static_cast<int>(ranges.size())) ? ranges[i] : 0;
      if (r >= static_cast<uint32_t>(p_.dmin)) {
        if (!valid || r < v) v = r;
        valid = true;
      } else if (!valid && k == step) {
        v = r;
      }
    }
    data += encode(std::min<uint32_t>(v, chars == 2 ? 4095 : 262143), chars);
  }
  std::string out = encode(timestamp_ms & 0xFFFFFF, 4);
  out += checksum(out);
  out += "\n";
  for (size_t a = 0; a < data.size(); a += 64) {
    const std::string l = data.substr(a, 64);
    out += l + checksum(l) + "\n";
  }
  return out;
}

std::string Device::handle(const std::string& command) {
  std::string c = command;
  c.erase(std::remove_if(c.begin(), c.end(), [](char x) { return x == '\r' || x == '\n'; }), c.end());
  if (c.size() < 2) return "";
  const std::string op = c.substr(0, 2);
  if (c == "SCIP2.0") return reply(c, "0E", {});  // already SCIP 2.0 (the device answers "0E" when it is)
  if (op == "VV")
    return reply(
        c, "00",
        {"VEND:Hokuyo Automatic Co.,Ltd.;", "PROD:SOKUIKI Sensor URG-04LX;", "FIRM:3.4.03(rescue_drivers emulator);",
         "PROT:SCIP 2.0;", "SERI:" + (p_.serial.empty() ? std::string("EMU0000001") : p_.serial) + ";"});
  if (op == "PP")
    return reply(c, "00",
                 {"MODL:URG-04LX(Hokuyo Automatic Co.,Ltd.);", "DMIN:" + std::to_string(p_.dmin) + ";",
                  "DMAX:" + std::to_string(p_.dmax) + ";", "ARES:" + std::to_string(p_.ares) + ";",
                  "AMIN:" + std::to_string(p_.amin) + ";", "AMAX:" + std::to_string(p_.amax) + ";",
                  "AFRT:" + std::to_string(p_.afrt) + ";", "SCAN:" + std::to_string(p_.scan_rpm) + ";"});
  if (op == "II")
    return reply(c, "00",
                 {"MODL:URG-04LX(Hokuyo Automatic Co.,Ltd.);", std::string("LASR:") + (laser_on_ ? "ON;" : "OFF;"),
                  "SCSP:" + std::to_string(p_.scan_rpm) + ";", "MESM:Measuring by Normal Mode;", "SBPS:115200;",
                  "TIME:" + encode(clock_ms & 0xFFFFFF, 4) + ";", "STAT:Stable;"});
  if (op == "BM") {
    const bool was = laser_on_;
    laser_on_ = true;
    return reply(c, was ? "02" : "00", {});
  }
  if (op == "QT") {
    laser_on_ = false;
    md_active_ = false;
    return reply(c, "00", {});
  }
  if (op == "RS") {
    laser_on_ = md_active_ = false;
    return reply(c, "00", {});
  }
  if (op == "GD" || op == "GS" || op == "MD" || op == "MS") {
    const bool md = op[0] == 'M';
    const size_t need = md ? 15 : 12;
    if (c.size() < need || !std::all_of(c.begin() + 2, c.begin() + need, [](char d) { return d >= '0' && d <= '9'; }))
      return reply(c, "01", {});  // malformed parameters
    const int start = std::atoi(c.substr(2, 4).c_str()), end = std::atoi(c.substr(6, 4).c_str());
    const int cluster = std::max(1, std::atoi(c.substr(10, 2).c_str()));
    if (start < p_.amin || end > p_.amax || end < start) return reply(c, "04", {});  // steps out of range
    const int chars = op[1] == 'D' ? 3 : 2;
    if (!md) {
      if (!laser_on_) return reply(c, "10", {});  // laser off
      std::string s = c + "\n00" + checksum("00") + "\n";
      return s + rangeBlock(last_ranges, start, end, cluster, chars, clock_ms) + "\n";
    }
    md_active_ = true;
    laser_on_ = true;
    md_echo_ = c.substr(0, 13);
    md_start_ = start, md_end_ = end, md_cluster_ = cluster, md_chars_ = chars;
    md_skip_ = std::atoi(c.substr(12, 1).c_str());
    md_remaining_ = std::atoi(c.substr(13, 2).c_str());
    md_continuous_ = md_remaining_ == 0;
    md_count_ = 0;
    return reply(c, "00", {});
  }
  return reply(c, "0E", {});  // unknown command
}

std::string Device::scanReply(const std::vector<uint32_t>& ranges, uint32_t timestamp_ms) {
  last_ranges = ranges;
  clock_ms = timestamp_ms;
  if (!md_active_) return "";
  if (md_skip_ > 0 && (md_count_++ % (md_skip_ + 1)) != 0) return "";
  int remaining = 0;
  if (!md_continuous_) {
    remaining = --md_remaining_;
    if (md_remaining_ <= 0) md_active_ = false;
  }
  std::string s = md_echo_ + twoDigits(remaining) + "\n99" + checksum("99") + "\n";
  return s + rangeBlock(ranges, md_start_, md_end_, md_cluster_, md_chars_, timestamp_ms) + "\n";
}

}  // namespace scip2
}  // namespace rescue_drivers
