#include "rescue_sim/wheel_ground.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace rescue_sim {

namespace {

constexpr double kGravity = 9.81;  // m/s^2

// Slip ratio at which a wheel of traction capacity `cap` (mu N / N0) gives the force u (exponential slip curve).
double slipFor(double u, double cap, double s0) {
  const double share = std::min(std::abs(u) / cap, 1.0 - 1e-12);
  return std::copysign(-s0 * std::log(1.0 - share), u);
}

}  // namespace

// Rubber wheels, order of magnitude from common friction and rolling-resistance tables; patches from the floor's
// make-up (puddles, sheets that slide, loose stones); slip constants small on hard floors, large on ground that
// shears under the wheel (debris, sand). Paper sheets: the sheet slides on the floor beneath (paper on steel or
// concrete, mu about 0.2; the RoboCup 2005 arena's newspapers, thesis 3.6.1). A scenario may give its own numbers.
bool surfacePreset(const char* name, Surface* s) {
  struct Preset {
    const char* name;
    Surface surface;
  };
  static const Preset presets[] = {
      {"dry_concrete", {0.8, 0.02, 0.05, 0.5, 0.05}}, {"wet_floor", {0.35, 0.02, 0.4, 0.3, 0.05}},
      {"loose_debris", {0.5, 0.12, 0.5, 0.2, 0.2}},   {"paper_sheets", {0.2, 0.03, 0.5, 0.4, 0.08}},
      {"steel_plate", {0.3, 0.015, 0.2, 0.5, 0.04}},  {"sand", {0.45, 0.2, 0.3, 0.3, 0.25}},
  };
  for (const Preset& p : presets)
    if (std::strcmp(p.name, name) == 0) {
      *s = p.surface;
      return true;
    }
  return false;
}

WheelGroundResult solveWheelGround(const WheelGroundOptions& o, double v, double omega, double accel,
                                   const std::array<WheelContact, 4>& contact) {
  WheelGroundResult r;
  const double b = o.wheel_base, l = o.axle_distance;
  // Load transfer: forward acceleration unloads the front pair, the centripetal one (v omega) the inner side.
  const double longitudinal = 2.0 * accel * o.com_height / (kGravity * l);
  const double lateral = 2.0 * v * omega * o.com_height / (kGravity * b);
  for (int w = 0; w < 4; ++w) {
    const bool front = w < 2, left = w % 2 == 0;
    r.load[w] = std::max(0.05, (1.0 + (front ? -longitudinal : longitudinal)) * (1.0 + (left ? -lateral : lateral)));
  }
  // Scrubbing: each wheel slides sideways at |omega| L/2; the friction it meets turns the body against the turn.
  const double scrub = std::tanh(std::abs(omega) * 0.5 * l / o.scrub_speed);
  double moment = 0.0;                                                    // N0 m
  const double lateral_share = 1.0 / std::sqrt(1.0 + (l / b) * (l / b));  // friction circle, see the header
  for (int w = 0; w < 4; ++w) moment += lateral_share * contact[w].friction * r.load[w] * 0.5 * l * scrub;
  const double turn_force = std::copysign(moment / b, omega);  // outer side +, inner side -
  for (int side = 0; side < 2; ++side) {
    const int f = side, rr = side + 2;  // LF/LR or RF/RR
    const double ground = side == 0 ? v - 0.5 * omega * b : v + 0.5 * omega * b;
    const double direction = ground / std::max(std::abs(ground), 0.01);  // rolling resistance opposes the motion
    double demand =
        2.0 * accel / kGravity +
        direction * (contact[f].rolling_resistance * r.load[f] + contact[rr].rolling_resistance * r.load[rr]) +
        (side == 0 ? -turn_force : turn_force);
    const double cap_f = contact[f].friction * r.load[f], cap_r = contact[rr].friction * r.load[rr];
    const double limit = o.max_traction_use * (cap_f + cap_r);
    if (std::abs(demand) > limit) {
      demand = std::copysign(limit, demand);
      r.clipped = true;
    }
    const double ref = std::max(std::abs(ground), o.reference_speed);
    // Both wheels of the side sit on one motor line: ground + ref s(u) + drop u is the same for both. Split the
    // demand between them by bisection on the front wheel's share (the difference of the two sides of that equation
    // grows with it, from -inf at the lower end to +inf at the upper).
    auto speedAtLine = [&](double u, double cap, double s0) {
      return ground + ref * slipFor(u, cap, s0) + o.motor_speed_drop * u;
    };
    const double s0_f = contact[f].slip_constant, s0_r = contact[rr].slip_constant;
    double lo = std::max(-cap_f, demand - cap_r), hi = std::min(cap_f, demand + cap_r);
    double u_f = 0.5 * (lo + hi);
    for (int it = 0; it < 60; ++it) {
      u_f = 0.5 * (lo + hi);
      if (speedAtLine(u_f, cap_f, s0_f) > speedAtLine(demand - u_f, cap_r, s0_r))
        hi = u_f;
      else
        lo = u_f;
    }
    const double u[2] = {u_f, demand - u_f};
    const int wheels[2] = {f, rr};
    const double caps[2] = {cap_f, cap_r}, s0[2] = {s0_f, s0_r};
    for (int k = 0; k < 2; ++k) {
      const int w = wheels[k];
      r.traction[w] = u[k];
      r.slip[w] = slipFor(u[k], caps[k], s0[k]);
      r.wheel_speed[w] = ground + ref * r.slip[w];
    }
  }
  return r;
}

}  // namespace rescue_sim
