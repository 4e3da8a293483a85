// Time synchronisation of a device's free-running counter with the host's clock, shared by the drivers (Hokuyo:
// 24-bit ms; MCU: 32-bit us). Each sample gives host_time - device_time = offset + delay (delay >= 0); the smallest
// over a sliding window is the best estimate of the offset, and the counter's wrap is unrolled. ROS-free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace rescue_drivers {

class ClockSync {
 public:
  // window: samples kept; bits: width of the device counter; tick_s: seconds per count.
  ClockSync(size_t window, int bits, double tick_s) : window_(window ? window : 1), bits_(bits), tick_(tick_s) {}
  // Host time (s) of an event the device stamped `count`, received at host time `received`.
  double stamp(uint32_t count, double received);
  // A device whose counter runs on the host's own clock (an emulator under a simulator stamps with the simulated
  // time): the stamp is the time of that counter value nearest to `received`, with no offset estimated. Needed
  // there because a simulated host clock can lag the simulator's own by more than the transmission delay, which
  // would bias the least-delay estimate early.
  void setSameClock(bool same) { same_clock_ = same; }
  // Device time (s since its counter's first reading, wraps unrolled) of `count`, without a host sample.
  double unrolled(uint32_t count);
  void reset() { samples_.clear(), wraps_ = 0, have_last_ = false; }

 private:
  size_t window_;
  int bits_;
  double tick_;
  std::vector<double> samples_;
  uint32_t last_ = 0;
  int64_t wraps_ = 0;
  bool have_last_ = false, same_clock_ = false;
};

}  // namespace rescue_drivers
