#include "rescue_drivers/scip2_host.h"

#include <algorithm>
#include <limits>
#include <thread>

namespace rescue_drivers {
namespace scip2 {

float rangeOf(uint32_t reading, int dmin) {
  if (reading >= static_cast<uint32_t>(std::max(1, dmin))) return reading * 1e-3f;
  return reading == 0 ? std::numeric_limits<float>::infinity() : std::numeric_limits<float>::quiet_NaN();
}

HostSession::HostSession(const HostOptions& options, std::function<void(const Scan&)> on_scan)
    : o_(options), on_scan_(std::move(on_scan)), sync_(static_cast<size_t>(std::max(1, options.time_sync_window))) {
  if (!(o_.poll_rate > 0)) o_.poll_rate = 10.0;
}

HostStats HostSession::stats() const {
  std::lock_guard<std::mutex> l(mutex_);
  HostStats s = stats_;
  return s;
}

// One request and its reply (other replies that arrive meanwhile, e.g. late MD scans, are skipped).
bool HostSession::request(ByteLink& link, const std::string& cmd, Response* out, double timeout_s, std::string* error) {
  if (!link.write(cmd, error)) return false;
  const std::string op = cmd.substr(0, 2);
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  char buf[4096];
  while (Clock::now() < until) {
    const int n = link.read(buf, sizeof buf, 50, error);
    if (n < 0) return false;
    parser_.feed(buf, n);
    Response r;
    while (parser_.next(&r))
      if (r.echo.compare(0, 2, op) == 0) {
        *out = r;
        return true;
      }
  }
  *error = "no reply to " + op;
  return false;
}

bool HostSession::connect(ByteLink& link, std::string* error) {
  parser_.clear();
  Response r;
  // Stop a stream left running by a previous session, then switch a SCIP 1.1 firmware to 2.0.
  link.write("QT\n", error);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  link.flushInput();
  std::string ignored;
  request(link, "SCIP2.0\n", &r, 0.5, &ignored);
  if (!request(link, "VV\n", &r, 1.0, error)) return false;
  auto vv = decodeParameters(r);
  if (!request(link, "PP\n", &r, 1.0, error)) return false;
  SensorParameters p;
  if (!sensorParameters(r, &p)) return (*error = "PP reply without the sensor's parameters"), false;
  if (!request(link, "BM\n", &r, 1.0, error)) return false;
  if (r.status != "00" && r.status != "02") return (*error = "BM refused: status " + r.status), false;
  if (!o_.polled) {
    if (!request(link, mdCommand(p.amin, p.amax, o_.cluster, 0, 0), &r, 1.0, error)) return false;
    if (r.status != "00") return (*error = "MD refused: status " + r.status), false;
  }
  params_ = p;
  sync_ = ClockSync(static_cast<size_t>(std::max(1, o_.time_sync_window)));
  sync_.setSameClock(o_.device_clock_is_ros_time);
  gd_outstanding_ = false;
  last_scan_ = Clock::now();
  std::lock_guard<std::mutex> l(mutex_);
  stats_.serial = vv.count("SERI") ? vv["SERI"] : "";
  stats_.firmware = vv.count("FIRM") ? vv["FIRM"] : "";
  return true;
}

bool HostSession::service(ByteLink& link, std::string* error) {
  if (!o_.polled) return true;
  // Polled: one GD at a time (a URG answers each with its next scan; more would queue up and age), at most at
  // poll_rate, and again after three scan periods without an answer (what came of it is dropped unfinished).
  const auto now = Clock::now();
  const auto gd_timeout = std::chrono::duration<double>(3.0 * 60.0 / std::max(1, params_.scan_rpm));
  if (gd_outstanding_ && now - gd_sent_ > gd_timeout) {
    parser_.clear();
    gd_outstanding_ = false;
    std::lock_guard<std::mutex> l(mutex_);
    ++stats_.gd_unanswered;
  }
  if (now >= next_poll_ && !gd_outstanding_) {
    next_poll_ = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o_.poll_rate));
    gd_outstanding_ = true;
    gd_sent_ = now;
    if (!link.write(gdCommand(params_.amin, params_.amax, o_.cluster), error)) return false;
  }
  return true;
}

void HostSession::onBytes(const char* data, int n, double received) {
  parser_.feed(data, n);
  const unsigned long rejected = parser_.stats().bad_checksum + parser_.stats().malformed;
  Response r;
  while (parser_.next(&r)) handle(r, received);
  // A reply that arrived corrupt still answered the outstanding GD: poll again without waiting for the timeout.
  if (o_.polled && parser_.stats().bad_checksum + parser_.stats().malformed > rejected) gd_outstanding_ = false;
  std::lock_guard<std::mutex> l(mutex_);
  stats_.parser = parser_.stats();
}

void HostSession::handle(const Response& r, double received) {
  const std::string op = r.echo.substr(0, 2);
  if (op != (o_.polled ? "GD" : "MD")) return;
  if (o_.polled) gd_outstanding_ = false;
  // A scan comes with status 99 in an MD stream, 00 as the answer to GD.
  const std::string ok_status = o_.polled ? "00" : "99";
  Scan s;
  std::string err;
  if (r.status != ok_status || !decodeScan(r, &s.data, &err)) {
    std::lock_guard<std::mutex> l(mutex_);
    ++stats_.bad_scans;
    stats_.last_error = r.status != ok_status ? op + " status " + r.status : err;
    return;
  }
  if (received <= 0.0) {  // simulated time not running yet: a stamp cannot be given (nor a sample taken)
    std::lock_guard<std::mutex> l(mutex_);
    ++stats_.no_clock;
    return;
  }
  s.params = params_;
  s.stamp = std::max(0.0, sync_.stamp(s.data.timestamp, received));
  last_scan_ = Clock::now();
  {
    std::lock_guard<std::mutex> l(mutex_);
    ++stats_.scans;
  }
  on_scan_(s);
}

void HostSession::goodbye(ByteLink& link) {
  std::string err;
  link.write("QT\n", &err);
}

}  // namespace scip2
}  // namespace rescue_drivers
