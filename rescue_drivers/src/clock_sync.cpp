#include "rescue_drivers/clock_sync.h"

#include <algorithm>
#include <cmath>

namespace rescue_drivers {

double ClockSync::unrolled(uint32_t count) {
  const uint64_t modulus = bits_ >= 32 ? (uint64_t(1) << 32) : (uint64_t(1) << bits_);
  count = static_cast<uint32_t>(count & (modulus - 1));
  if (have_last_ && count < last_ && last_ - count > modulus / 2) ++wraps_;
  last_ = count;
  have_last_ = true;
  return (static_cast<double>(wraps_) * static_cast<double>(modulus) + count) * tick_;
}

double ClockSync::stamp(uint32_t count, double received) {
  if (same_clock_) {
    const double period = (bits_ >= 32 ? 4294967296.0 : static_cast<double>(uint64_t(1) << bits_)) * tick_;
    const uint64_t modulus = bits_ >= 32 ? (uint64_t(1) << 32) : (uint64_t(1) << bits_);
    const double device = static_cast<double>(count & (modulus - 1)) * tick_;
    return device + std::round((received - device) / period) * period;
  }
  const double device_s = unrolled(count);
  samples_.push_back(received - device_s);
  if (samples_.size() > window_) samples_.erase(samples_.begin());
  return device_s + *std::min_element(samples_.begin(), samples_.end());
}

}  // namespace rescue_drivers
