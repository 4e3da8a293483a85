#include "rescue_drivers/xbus.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace rescue_drivers {
namespace xbus {

std::vector<uint8_t> encode(const Message& m) {
  std::vector<uint8_t> f = {kPreamble, m.bus, m.mid};
  if (m.payload.size() < 255) {
    f.push_back(static_cast<uint8_t>(m.payload.size()));
  } else {
    f.push_back(0xFF);  // extended length: two bytes follow
    f.push_back(static_cast<uint8_t>(m.payload.size() >> 8));
    f.push_back(static_cast<uint8_t>(m.payload.size() & 0xFF));
  }
  f.insert(f.end(), m.payload.begin(), m.payload.end());
  uint8_t sum = 0;
  for (size_t i = 1; i < f.size(); ++i) sum += f[i];
  f.push_back(static_cast<uint8_t>(-sum));
  return f;
}

void StreamParser::feed(const uint8_t* data, size_t n) {
  buffer_.insert(buffer_.end(), data, data + n);
  if (buffer_.size() > (1u << 17)) {
    stats_.bytes_dropped += buffer_.size() - 4096;
    buffer_.erase(buffer_.begin(), buffer_.end() - 4096);
  }
}

bool StreamParser::next(Message* out) {
  for (;;) {
    // A frame starts with FA FF (the bus master's id) in every message a device sends to the host.
    size_t p = 0;
    while (p + 1 < buffer_.size() && !(buffer_[p] == kPreamble && buffer_[p + 1] == kBusMaster)) ++p;
    stats_.bytes_dropped += p;
    buffer_.erase(buffer_.begin(), buffer_.begin() + p);
    if (buffer_.size() < 4) return false;
    size_t len = buffer_[3], head = 4;
    if (len == 0xFF) {
      if (buffer_.size() < 6) return false;
      len = static_cast<size_t>(buffer_[4]) << 8 | buffer_[5];
      head = 6;
    }
    if (buffer_.size() < head + len + 1) return false;
    uint8_t sum = 0;
    for (size_t i = 1; i < head + len + 1; ++i) sum += buffer_[i];
    if (sum != 0) {
      ++stats_.bad_checksum;
      ++stats_.bytes_dropped;
      buffer_.erase(buffer_.begin());  // resynchronise on the next preamble
      continue;
    }
    out->bus = buffer_[1];
    out->mid = buffer_[2];
    out->payload.assign(buffer_.begin() + head, buffer_.begin() + head + len);
    buffer_.erase(buffer_.begin(), buffer_.begin() + head + len + 1);
    ++stats_.messages;
    return true;
  }
}

namespace {
uint32_t be32(const uint8_t* p) { return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]; }
double f32(const uint8_t* p) {
  const uint32_t u = be32(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
double f64(const uint8_t* p) {
  const uint64_t u = uint64_t(be32(p)) << 32 | be32(p + 4);
  double d;
  std::memcpy(&d, &u, 8);
  return d;
}
// Fixed point 12.20 (4 bytes) and 16.32 (6 bytes) of MTData2.
double fp1220(const uint8_t* p) { return static_cast<int32_t>(be32(p)) / 1048576.0; }
double fp1632(const uint8_t* p) {
  const int64_t frac = be32(p);
  const int16_t whole = static_cast<int16_t>(p[4] << 8 | p[5]);
  return whole + frac / 4294967296.0;
}
// Values of a group: float32, fp12.20, fp16.32 or float64 by the id's low two bits.
bool values(uint16_t id, const uint8_t* p, int size, int n, double* out) {
  static const int width[4] = {4, 4, 6, 8};
  const int fmt = id & 0x3, w = width[fmt];
  if (size != n * w) return false;
  for (int i = 0; i < n; ++i) {
    const uint8_t* q = p + i * w;
    out[i] = fmt == 0 ? f32(q) : fmt == 1 ? fp1220(q) : fmt == 2 ? fp1632(q) : f64(q);
  }
  return true;
}
}  // namespace

bool decodeMtData2(const std::vector<uint8_t>& payload, Sample* out, std::string* error) {
  Sample s;
  size_t p = 0;
  auto fail = [&](const std::string& e) {
    if (error) *error = e;
    return false;
  };
  while (p < payload.size()) {
    if (p + 3 > payload.size()) return fail("truncated group header");
    const uint16_t id = static_cast<uint16_t>(payload[p] << 8 | payload[p + 1]);
    const int size = payload[p + 2];
    const uint8_t* d = payload.data() + p + 3;
    if (p + 3 + size > payload.size()) return fail("group overruns the payload");
    const uint16_t type = id & 0xFFF0;  // without format and coordinate-frame bits
    bool ok = true;
    switch (type) {
      case 0x1020:
        ok = size == 2;
        if (ok) s.counter = static_cast<uint16_t>(d[0] << 8 | d[1]), s.has_counter = true;
        break;
      case 0x1060:
        ok = size == 4;
        if (ok) s.sample_time_fine = be32(d), s.has_sample_time = true;
        break;
      case 0x2010:
        ok = values(id, d, size, 4, s.quaternion.data());
        s.has_quaternion = ok;
        break;
      case 0x2030:
        ok = values(id, d, size, 3, s.euler_deg.data());
        s.has_euler = ok;
        break;
      case 0x4020:
        ok = values(id, d, size, 3, s.acceleration.data());
        s.has_acceleration = ok;
        break;
      case 0x8020:
        ok = values(id, d, size, 3, s.rate_of_turn.data());
        s.has_rate_of_turn = ok;
        break;
      case 0xC020:
        ok = values(id, d, size, 3, s.magnetic.data());
        s.has_magnetic = ok;
        break;
      case 0xE020:
        ok = size == 4;
        if (ok) s.status = be32(d), s.has_status = true;
        break;
      default: ++s.unknown_groups;
    }
    if (!ok) return fail("group 0x" + std::to_string(id) + " has an unexpected size " + std::to_string(size));
    p += 3 + size;
  }
  *out = s;
  return true;
}

bool decodeMtData(const std::vector<uint8_t>& payload, uint16_t mode, uint32_t settings, Sample* out,
                  std::string* error) {
  Sample s;
  size_t p = 0;
  auto fail = [&](const char* e) {
    if (error) *error = e;
    return false;
  };
  auto need = [&](size_t n) { return p + n <= payload.size(); };
  auto floats = [&](double* dst, int n) {
    for (int i = 0; i < n; ++i, p += 4) dst[i] = f32(payload.data() + p);
  };
  if (mode & 0x0002) {
    if (!need(36)) return fail("short calibrated data");
    floats(s.acceleration.data(), 3);
    floats(s.rate_of_turn.data(), 3);
    floats(s.magnetic.data(), 3);
    s.has_acceleration = s.has_rate_of_turn = s.has_magnetic = true;
  }
  if (mode & 0x0004) {
    const int form = (settings >> 2) & 0x3;
    if (form == 0) {
      if (!need(16)) return fail("short quaternion");
      floats(s.quaternion.data(), 4);
      s.has_quaternion = true;
    } else if (form == 1) {
      if (!need(12)) return fail("short Euler angles");
      floats(s.euler_deg.data(), 3);
      s.has_euler = true;
    } else {
      if (!need(36)) return fail("short matrix");
      double m[9];
      floats(m, 9);
      // Rotation matrix (row major, sensor to global) to a quaternion.
      const double w = std::sqrt(std::max(0.0, 1.0 + m[0] + m[4] + m[8])) / 2.0;
      s.quaternion = {w, (m[7] - m[5]) / (4 * w + 1e-12), (m[2] - m[6]) / (4 * w + 1e-12),
                      (m[3] - m[1]) / (4 * w + 1e-12)};
      s.has_quaternion = true;
    }
  }
  if (settings & 0x1) {
    if (!need(2)) return fail("short sample counter");
    s.counter = static_cast<uint16_t>(payload[p] << 8 | payload[p + 1]);
    s.has_counter = true;
    p += 2;
  }
  if (p != payload.size()) return fail("payload longer than the configured layout");
  *out = s;
  return true;
}

std::vector<uint8_t> encodeMtData2(const Sample& s) {
  std::vector<uint8_t> p;
  auto group = [&](uint16_t id, const std::vector<uint8_t>& d) {
    p.push_back(static_cast<uint8_t>(id >> 8));
    p.push_back(static_cast<uint8_t>(id & 0xFF));
    p.push_back(static_cast<uint8_t>(d.size()));
    p.insert(p.end(), d.begin(), d.end());
  };
  auto floats = [](const double* v, int n) {
    std::vector<uint8_t> d;
    for (int i = 0; i < n; ++i) {
      const float f = static_cast<float>(v[i]);
      uint32_t u;
      std::memcpy(&u, &f, 4);
      for (int k = 3; k >= 0; --k) d.push_back(static_cast<uint8_t>(u >> (8 * k)));
    }
    return d;
  };
  auto u32 = [](uint32_t v) {
    return std::vector<uint8_t>{uint8_t(v >> 24), uint8_t(v >> 16), uint8_t(v >> 8), uint8_t(v)};
  };
  if (s.has_counter) group(0x1020, {static_cast<uint8_t>(s.counter >> 8), static_cast<uint8_t>(s.counter & 0xFF)});
  if (s.has_sample_time) group(0x1060, u32(s.sample_time_fine));
  if (s.has_quaternion) group(0x2010, floats(s.quaternion.data(), 4));
  if (s.has_euler) group(0x2030, floats(s.euler_deg.data(), 3));
  if (s.has_acceleration) group(0x4020, floats(s.acceleration.data(), 3));
  if (s.has_rate_of_turn) group(0x8020, floats(s.rate_of_turn.data(), 3));
  if (s.has_magnetic) group(0xC020, floats(s.magnetic.data(), 3));
  if (s.has_status) group(0xE020, u32(s.status));
  return p;
}

std::vector<uint8_t> encodeMtData(const Sample& s, uint16_t mode, uint32_t settings) {
  std::vector<uint8_t> p;
  auto floats = [&](const double* v, int n) {
    for (int i = 0; i < n; ++i) {
      const float f = static_cast<float>(v[i]);
      uint32_t u;
      std::memcpy(&u, &f, 4);
      for (int k = 3; k >= 0; --k) p.push_back(static_cast<uint8_t>(u >> (8 * k)));
    }
  };
  if (mode & 0x0002) {
    floats(s.acceleration.data(), 3);
    floats(s.rate_of_turn.data(), 3);
    floats(s.magnetic.data(), 3);
  }
  if (mode & 0x0004) {
    if (((settings >> 2) & 0x3) == 1) {
      const auto e = eulerFromQuaternion(s.quaternion);
      floats(e.data(), 3);
    } else {
      floats(s.quaternion.data(), 4);
    }
  }
  if (settings & 0x1) {
    p.push_back(static_cast<uint8_t>(s.counter >> 8));
    p.push_back(static_cast<uint8_t>(s.counter & 0xFF));
  }
  return p;
}

std::array<double, 4> quaternionFromEuler(const std::array<double, 3>& e) {
  const double r = e[0] * M_PI / 360.0, p = e[1] * M_PI / 360.0, y = e[2] * M_PI / 360.0;  // half angles
  const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p), cy = std::cos(y),
               sy = std::sin(y);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}

// The Xsens convention (roll, pitch, yaw about x, y, z; pitch within +-90 deg). Not Eigen's eulerAngles(2, 1, 0),
// whose first angle lies in [0, pi] and so is not the device's yaw range.
std::array<double, 3> eulerFromQuaternion(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double k = 180.0 / M_PI;
  return {k * std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)),
          k * std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0)),
          k * std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))};
}

bool orientation(const Sample& s, std::array<double, 4>* q) {
  if (s.has_quaternion)
    *q = s.quaternion;
  else if (s.has_euler)
    *q = quaternionFromEuler(s.euler_deg);
  else
    return false;
  return true;
}

Message outputConfiguration(const std::vector<std::pair<uint16_t, uint16_t>>& items) {
  Message m;
  m.mid = SET_OUTPUT_CONFIGURATION;
  for (const auto& it : items) {
    m.payload.push_back(static_cast<uint8_t>(it.first >> 8));
    m.payload.push_back(static_cast<uint8_t>(it.first & 0xFF));
    m.payload.push_back(static_cast<uint8_t>(it.second >> 8));
    m.payload.push_back(static_cast<uint8_t>(it.second & 0xFF));
  }
  return m;
}

std::vector<Message> Device::handle(const Message& m) {
  switch (m.mid) {
    case GO_TO_CONFIG: measuring_ = false; break;
    case GO_TO_MEASUREMENT: measuring_ = true; break;
    case SET_OUTPUT_CONFIGURATION: legacy_ = false; break;
    case SET_OUTPUT_MODE:
      if (m.payload.size() == 2) legacy_ = true, legacy_mode_ = static_cast<uint16_t>(m.payload[0] << 8 | m.payload[1]);
      break;
    case SET_OUTPUT_SETTINGS:
      if (m.payload.size() == 4)
        legacy_ = true, legacy_settings_ = uint32_t(m.payload[0]) << 24 | uint32_t(m.payload[1]) << 16 |
                                           uint32_t(m.payload[2]) << 8 | m.payload[3];
      break;
    case SET_FILTER_PROFILE:
    case REQ_DID:
    case SET_PERIOD: break;
    default: {
      Message e;
      e.mid = ERROR;
      e.payload = {0x04};  // invalid message
      return {e};
    }
  }
  Message ack;
  ack.mid = static_cast<uint8_t>(m.mid + 1);
  return {ack};
}

std::optional<Message> Device::measurement(Sample s) {
  if (!measuring_) return std::nullopt;
  s.counter = counter_++;
  s.has_counter = true;
  Message m;
  m.mid = legacy_ ? MT_DATA : MT_DATA2;
  m.payload = legacy_ ? encodeMtData(s, legacy_mode_, legacy_settings_) : encodeMtData2(s);
  return m;
}

}  // namespace xbus
}  // namespace rescue_drivers
