// The skeleton every serial driver shares (Hokuyo, Xsens, RFID reader, MCU): a worker thread owns the port; it
// opens it, runs the protocol session's handshake, then reads and services the session until the device falls
// silent for the session's data timeout or the port fails; then it closes the port and reopens it with exponential
// back-off, for as long as the driver runs. The protocol itself lives in a DeviceSession (ROS-free, tested against
// the device-side classes the emulators use); the nodelets add parameters, messages and diagnostics
// (src/nodelets/serial_driver.h). ROS-free: POSIX only.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "rescue_drivers/backoff.h"
#include "rescue_drivers/serial_port.h"

namespace rescue_drivers {

// The host side of one device protocol. The runner calls everything from its worker thread; a session that also
// takes calls from other threads (commands, memory requests) guards its own state.
class DeviceSession {
 public:
  using Clock = std::chrono::steady_clock;
  virtual ~DeviceSession() = default;
  // The handshake on a freshly opened port: configure the device and start its data. False and *error if the
  // device did not answer as it should.
  virtual bool connect(ByteLink& link, std::string* error) = 0;
  // Bytes that arrived, read at `received` (s, host clock: ROS time, for stamps).
  virtual void onBytes(const char* data, int n, double received) = 0;
  // Work due now: commands, polls, queued requests. May block up to readTimeoutMs(). False and *error if the link
  // failed.
  virtual bool service(ByteLink& /*link*/, std::string* /*error*/) { return true; }
  // The longest the runner waits for bytes before service() is due again (ms).
  virtual int readTimeoutMs() const { return 50; }
  // The last time valid data came (steady clock); the runner reconnects after dataTimeout() s without any.
  virtual Clock::time_point lastData() const = 0;
  virtual double dataTimeout() const = 0;
  // The link is gone (reconnection follows): forget what belonged to it.
  virtual void disconnected() {}
  // The driver stops while connected: leave the device quiet (e.g. stop a laser's stream).
  virtual void goodbye(ByteLink& /*link*/) {}
};

struct SerialDeviceOptions {
  std::string port;            // device path
  int baud = 115200;           // RS-232 only (USB-ACM and pseudo-terminals ignore it)
  double reconnect_min = 0.5;  // s, first back-off
  double reconnect_max = 8.0;  // s, longest back-off
  // Silence is measured on the host clock the runner stamps with (ROS time) instead of the steady clock: for a
  // device whose clock is ROS time (an emulator fed by a simulator), which is not silent while simulated time stands.
  bool silence_on_host_clock = false;
};

struct SerialDeviceStatus {
  bool connected = false;
  unsigned long connects = 0, disconnects = 0;
  std::string last_error;
};

class SerialDeviceRunner {
 public:
  enum class Level { INFO, WARN };
  // `now` gives the host time stamped on arrivals (ROS time in the nodelets); `log` receives what the driver
  // should log (a connection made, lost, retried).
  SerialDeviceRunner(const SerialDeviceOptions& options, DeviceSession& session, std::function<double()> now,
                     std::function<void(Level, const std::string&)> log);
  ~SerialDeviceRunner();
  SerialDeviceRunner(const SerialDeviceRunner&) = delete;
  SerialDeviceRunner& operator=(const SerialDeviceRunner&) = delete;

  void start();
  void stop();  // joins the worker; safe to call twice
  bool running() const { return running_; }
  SerialDeviceStatus status() const;
  const SerialDeviceOptions& options() const { return o_; }
  // For sessions whose service() waits: true while the runner should keep going.
  const std::atomic<bool>& keepGoing() const { return running_; }

 private:
  void run();
  void lost(const std::string& why);
  bool silent();  // no valid data for the session's data timeout

  SerialDeviceOptions o_;
  DeviceSession& session_;
  std::function<double()> now_;
  std::function<void(Level, const std::string&)> log_;
  SerialPort port_;
  Backoff backoff_;
  std::atomic<bool> running_{false};
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  SerialDeviceStatus status_;
  DeviceSession::Clock::time_point seen_last_data_;  // host-clock silence: the session's last data as last seen
  double host_last_data_ = 0.0;                      // and the host time it was first seen at
  std::thread thread_;
};

}  // namespace rescue_drivers
