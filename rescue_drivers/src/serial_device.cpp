#include "rescue_drivers/serial_device.h"

#include <cstdio>

namespace rescue_drivers {

SerialDeviceRunner::SerialDeviceRunner(const SerialDeviceOptions& options, DeviceSession& session,
                                       std::function<double()> now, std::function<void(Level, const std::string&)> log)
    : o_(options), session_(session), now_(std::move(now)), log_(std::move(log)) {
  backoff_.set(o_.reconnect_min, o_.reconnect_max);
}

SerialDeviceRunner::~SerialDeviceRunner() { stop(); }

void SerialDeviceRunner::start() {
  if (running_) return;
  running_ = true;
  thread_ = std::thread(&SerialDeviceRunner::run, this);
}

void SerialDeviceRunner::stop() {
  running_ = false;
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

SerialDeviceStatus SerialDeviceRunner::status() const {
  std::lock_guard<std::mutex> l(mutex_);
  return status_;
}

void SerialDeviceRunner::lost(const std::string& why) {
  log_(Level::WARN, o_.port + ": " + why + "; reconnecting");
  port_.close();
  session_.disconnected();
  std::lock_guard<std::mutex> l(mutex_);
  status_.connected = false;
  status_.last_error = why;
  ++status_.disconnects;
}

bool SerialDeviceRunner::silent() {
  if (!o_.silence_on_host_clock)
    return DeviceSession::Clock::now() - session_.lastData() > std::chrono::duration<double>(session_.dataTimeout());
  const double now = now_();
  const auto last = session_.lastData();
  if (last != seen_last_data_ || host_last_data_ <= 0.0) {
    seen_last_data_ = last;
    host_last_data_ = now;
  }
  return now > 0.0 && now - host_last_data_ > session_.dataTimeout();
}

void SerialDeviceRunner::run() {
  char buf[8192];
  bool connected = false;
  while (running_) {
    if (!connected) {
      std::string err;
      if (port_.open(o_.port, o_.baud, &err) && session_.connect(port_, &err)) {
        connected = true;
        backoff_.reset();
        {
          std::lock_guard<std::mutex> l(mutex_);
          status_.connected = true;
          ++status_.connects;
        }
        log_(Level::INFO, "connected on " + o_.port);
        seen_last_data_ = session_.lastData();
        host_last_data_ = now_();
        continue;
      }
      port_.close();
      session_.disconnected();
      {
        std::lock_guard<std::mutex> l(mutex_);
        status_.last_error = err;
      }
      char retry[64];
      std::snprintf(retry, sizeof retry, "; retrying in %.1f s", backoff_.delay());
      log_(Level::WARN, o_.port + ": " + err + retry);
      // On the condition variable rather than Backoff::wait: stop() wakes it at once.
      std::unique_lock<std::mutex> l(mutex_);
      wake_.wait_for(l, std::chrono::duration<double>(backoff_.delay()), [this] { return !running_; });
      backoff_.grow();
      continue;
    }
    std::string err;
    if (!session_.service(port_, &err)) {
      lost(err);
      connected = false;
      continue;
    }
    const int n = port_.read(buf, sizeof buf, session_.readTimeoutMs(), &err);
    if (n < 0) {
      lost("device gone: " + err);
      connected = false;
      continue;
    }
    if (n > 0) session_.onBytes(buf, n, now_());
    if (silent()) {
      char why[64];
      std::snprintf(why, sizeof why, "no data for %.1f s", session_.dataTimeout());
      lost(why);
      connected = false;
    }
  }
  if (connected) session_.goodbye(port_);
  port_.close();
}

}  // namespace rescue_drivers
