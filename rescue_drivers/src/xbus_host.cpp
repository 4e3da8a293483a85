#include "rescue_drivers/xbus_host.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rescue_drivers {
namespace xbus {

HostSession::HostSession(const HostOptions& options, std::function<void(const Sample&, double)> on_sample)
    : o_(options), on_sample_(std::move(on_sample)) {
  legacy_ = o_.message_format != "mtdata2";
  legacy_settings_ = 0x1u | (o_.message_format == "mtdata_euler" ? 0x4u : 0x0u);  // sample counter; orientation form
  sync_ = ClockSync(static_cast<size_t>(std::max(1, o_.time_sync_window)), 32, 1e-4);
  sync_.setSameClock(o_.device_clock_is_ros_time);
}

HostStats HostSession::stats() const {
  std::lock_guard<std::mutex> l(mutex_);
  return stats_;
}

// Sends a message and waits for its acknowledgement (MID + 1); measurements arriving meanwhile are skipped.
bool HostSession::request(ByteLink& link, const Message& m, double timeout_s, std::string* error) {
  const auto bytes = encode(m);
  if (!link.write(std::string(bytes.begin(), bytes.end()), error)) return false;
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  char buf[2048];
  while (Clock::now() < until) {
    const int n = link.read(buf, sizeof buf, 20, error);
    if (n < 0) return false;
    parser_.feed(reinterpret_cast<const uint8_t*>(buf), n);
    Message r;
    while (parser_.next(&r)) {
      if (r.mid == ERROR)
        return (*error = "device error " + std::to_string(r.payload.empty() ? 0 : r.payload[0])), false;
      if (r.mid == static_cast<uint8_t>(m.mid + 1)) return true;
    }
  }
  char mid[8];
  std::snprintf(mid, sizeof mid, "0x%02X", m.mid);
  *error = std::string("no acknowledgement of message ") + mid;
  return false;
}

bool HostSession::connect(ByteLink& link, std::string* error) {
  Message m;
  m.mid = GO_TO_CONFIG;
  if (!request(link, m, 1.0, error)) return false;
  const uint16_t hz = static_cast<uint16_t>(std::clamp(o_.rate, 1, 400));
  if (legacy_) {
    Message mode, settings, period;
    mode.mid = SET_OUTPUT_MODE;
    mode.payload = {0x00, static_cast<uint8_t>(kLegacyMode)};
    settings.mid = SET_OUTPUT_SETTINGS;
    settings.payload = {0, 0, 0, static_cast<uint8_t>(legacy_settings_)};
    period.mid = SET_PERIOD;
    const uint16_t ticks = static_cast<uint16_t>(115200 / std::clamp(o_.rate, 1, 512));
    period.payload = {static_cast<uint8_t>(ticks >> 8), static_cast<uint8_t>(ticks & 0xFF)};
    if (!request(link, mode, 1.0, error) || !request(link, settings, 1.0, error) || !request(link, period, 1.0, error))
      return false;
  } else if (!request(link,
                      outputConfiguration(
                          {{0x1020, 0xFFFF}, {0x1060, 0xFFFF}, {0x2010, hz}, {0x4020, hz}, {0x8020, hz}, {0xC020, hz}}),
                      1.0, error)) {
    return false;
  }
  if (o_.filter_profile > 0) {
    Message f;
    f.mid = SET_FILTER_PROFILE;
    f.payload = {static_cast<uint8_t>(o_.filter_profile >> 8), static_cast<uint8_t>(o_.filter_profile & 0xFF)};
    if (!request(link, f, 1.0, error)) return false;
  }
  m.mid = GO_TO_MEASUREMENT;
  if (!request(link, m, 1.0, error)) return false;
  sync_.reset();  // the device's counter may have restarted
  have_counter_ = false;
  last_data_ = Clock::now();
  return true;
}

void HostSession::onBytes(const char* data, int n, double received) {
  parser_.feed(reinterpret_cast<const uint8_t*>(data), n);
  Message m;
  while (parser_.next(&m)) handle(m, received);
  std::lock_guard<std::mutex> l(mutex_);
  stats_.parser = parser_.stats();
}

void HostSession::handle(const Message& m, double received) {
  if (m.mid == ERROR) {
    std::lock_guard<std::mutex> l(mutex_);
    ++stats_.device_errors;
    return;
  }
  if (m.mid != (legacy_ ? MT_DATA : MT_DATA2)) return;
  if (received <= 0.0) {  // simulated time not running yet: no stamp can be given (nor a sync sample taken)
    std::lock_guard<std::mutex> l(mutex_);
    ++stats_.no_clock;
    return;
  }
  Sample s;
  std::string err;
  const bool decoded =
      legacy_ ? decodeMtData(m.payload, kLegacyMode, legacy_settings_, &s, &err) : decodeMtData2(m.payload, &s, &err);
  std::array<double, 4> q;
  if (!decoded || !orientation(s, &q)) {
    std::lock_guard<std::mutex> l(mutex_);
    ++stats_.bad_samples;
    stats_.last_error = decoded ? "sample without orientation" : err;
    return;
  }
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!std::isfinite(qn) || std::abs(qn - 1.0) > 0.01) {  // a checksum-valid frame with nonsense in it
    std::lock_guard<std::mutex> l(mutex_);
    ++stats_.bad_samples;
    stats_.last_error = "orientation not a unit quaternion";
    return;
  }
  for (double& c : q) c /= qn;
  s.quaternion = q;
  s.has_quaternion = true;
  // The device's sample time (10 kHz counter) synchronised to the host when it sends one; else the arrival.
  const double stamp = s.has_sample_time ? std::max(0.0, sync_.stamp(s.sample_time_fine, received)) : received;
  last_data_ = Clock::now();
  {
    std::lock_guard<std::mutex> l(mutex_);
    if (s.has_counter && have_counter_ && static_cast<uint16_t>(last_counter_ + 1) != s.counter)
      stats_.lost_samples += static_cast<uint16_t>(s.counter - last_counter_ - 1);
    last_counter_ = s.counter;
    have_counter_ = s.has_counter;
    ++stats_.samples;
  }
  on_sample_(s, stamp);
}

}  // namespace xbus
}  // namespace rescue_drivers
