// Distinct values for every field of a message under test: each call hands out the next number (within the
// field's type), a string of its own, a time of its own; arrays get varying lengths.
#pragma once

#include <cstdint>
#include <string>
#include <type_traits>

#include <ros/duration.h>
#include <ros/time.h>

namespace filled {

class Filler {
 public:
  template <class T>
  std::enable_if_t<std::is_integral<T>::value && !std::is_same<T, bool>::value> operator()(T& v) {
    // 1..100 then wrapping: fits int8 and uint8; signed fields get negative values half of the time.
    const int64_t k = next() % 100 + 1;
    v = static_cast<T>(std::is_signed<T>::value && k % 2 ? -k : k);
  }
  void operator()(bool& v) { v = next() % 2 == 1; }
  // Exact in float32: integers plus a quarter.
  void operator()(float& v) { v = static_cast<float>(next()) + 0.25f; }
  void operator()(double& v) { v = static_cast<double>(next()) + 0.125; }
  void operator()(std::string& v) { v = "s" + std::to_string(next()); }
  void operator()(ros::Time& v) {
    v = ros::Time(1767225600 + static_cast<uint32_t>(next()), 1000u * static_cast<uint32_t>(next()));
  }
  void operator()(ros::Duration& v) {
    v = ros::Duration(static_cast<int32_t>(next()), 1000 * static_cast<int32_t>(next()));
  }
  size_t length() { return static_cast<size_t>(next() % 3 + 1); }
  template <class A>
  void size(A&) {}  // fixed-size arrays keep theirs
  uint64_t count() const { return n_; }

 private:
  uint64_t next() { return ++n_; }
  uint64_t n_ = 0;
};

}  // namespace filled
