// The faults a device emulator makes on command (both emulators share them): "corrupt N" flips a bit in each of the
// next N replies, "garbage N" puts junk bytes before them, "truncate N" cuts them in half, "silence S" drops every
// reply for S seconds, "deaf S" ignores every byte the host sends for S seconds (a cut transmit line), "unplug S" makes
// the device disappear for S seconds. ROS-free; times in seconds of any clock.
#pragma once

#include <cstdint>
#include <random>
#include <sstream>
#include <string>

namespace rescue_drivers {

class EmulatedFaults {
 public:
  // Parses a command; false if it is not one of the above. *unplug_for is set (> 0) for "unplug S".
  bool command(const std::string& text, double now, double* unplug_for) {
    std::istringstream in(text);
    std::string what;
    double v = 1;
    in >> what >> v;
    *unplug_for = 0.0;
    if (what == "corrupt")
      corrupt_ += static_cast<int>(v);
    else if (what == "garbage")
      garbage_ += static_cast<int>(v);
    else if (what == "truncate")
      truncate_ += static_cast<int>(v);
    else if (what == "silence")
      silent_until_ = now + v;
    else if (what == "deaf")
      deaf_until_ = now + v;
    else if (what == "unplug")
      *unplug_for = v;
    else
      return false;
    return true;
  }
  bool silent(double now) const { return now < silent_until_; }
  bool deaf(double now) const { return now < deaf_until_; }
  // The reply as the faulty device sends it; `protect` leading bytes are left intact (a flip there would only make
  // the reply unrecognisable, which garbage already tests).
  std::string apply(std::string bytes, size_t protect = 2) {
    if (corrupt_ > 0 && bytes.size() > protect + 1) {
      bytes[protect + rng_() % (bytes.size() - protect)] ^= static_cast<char>(1 << (rng_() % 8));
      --corrupt_;
    }
    if (truncate_ > 0) {
      bytes = bytes.substr(0, bytes.size() / 2);
      --truncate_;
    }
    if (garbage_ > 0) {
      std::string junk;
      for (int i = 0; i < 13; ++i) junk += static_cast<char>(rng_() % 256);
      bytes = junk + bytes;
      --garbage_;
    }
    return bytes;
  }

 private:
  int corrupt_ = 0, garbage_ = 0, truncate_ = 0;
  double silent_until_ = -1e300, deaf_until_ = -1e300;
  std::mt19937 rng_{1};
};

}  // namespace rescue_drivers
