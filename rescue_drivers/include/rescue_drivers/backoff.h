// Exponential back-off between attempts to reopen a device, shared by the drivers. ROS-free.
#pragma once

#include <algorithm>
#include <chrono>
#include <thread>

namespace rescue_drivers {

class Backoff {
 public:
  Backoff(double min_s = 0.5, double max_s = 8.0) { set(min_s, max_s); }
  void set(double min_s, double max_s) { min_ = std::max(0.01, min_s), max_ = std::max(min_, max_s), delay_ = min_; }
  double delay() const { return delay_; }  // s, the next wait
  void reset() { delay_ = min_; }          // after a successful connection
  // Waits the current delay in small steps (returning early once keep_going() is false), then doubles it.
  template <class KeepGoing>
  void wait(KeepGoing keep_going) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(delay_);
    while (keep_going() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    grow();
  }
  void grow() { delay_ = std::min(max_, 2.0 * delay_); }

 private:
  double min_ = 0.5, max_ = 8.0, delay_ = 0.5;
};

}  // namespace rescue_drivers
