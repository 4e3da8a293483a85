// A ramp world for the elevation tests: true height and a beam cast onto it.
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace rescue_mapping_test {

// A ramp rising 0.3 m over x in [1, 3] m (flat 0 before, 0.3 after): true height.
inline double ramp(double x) { return x < 1.0 ? 0.0 : x > 3.0 ? 0.3 : 0.15 * (x - 1.0); }

// Range of a beam from p along unit direction u to the ramp surface (bisection on the height difference); inf if
// the surface lies beyond max_range.
inline double castToRamp(const Eigen::Vector3d& p, const Eigen::Vector3d& u, double max_range) {
  double lo = 0.0, hi = max_range;
  auto above = [&](double t) {
    const Eigen::Vector3d q = p + t * u;
    return q.z() - ramp(q.x());
  };
  if (above(hi) > 0.0) return std::numeric_limits<double>::infinity();
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (above(mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace rescue_mapping_test
