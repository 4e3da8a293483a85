// Wheel-ground contact of the 4-wheel skid-steered Zerg (issue 19, part 1): how far each wheel's measured travel is
// off its travel over the ground, from the forces the commanded motion needs and the traction the surface under that
// wheel gives. ROS-free.
//
// The body moves as commanded (the simulator's kinematic truth); what that motion costs each wheel is:
//   - acceleration: the side pushes m a / 2, shared by its two wheels in proportion to their load;
//   - rolling resistance c_rr N of each wheel (soft or loose ground costs more);
//   - the skid turn: the wheels scrub sideways, a yaw moment sum(mu_lat N L/2) that the sides must overcome with
//     opposite longitudinal forces +-M/B (the outer pair pushes, the inner pair brakes);
//   - load transfer: the front wheels unload under acceleration, the inner pair in a turn (centre of mass height h).
// A wheel's traction follows the exponential slip curve F = mu N (1 - exp(-|s| / s0)) sign(s) (s: slip ratio,
// wheel speed over ground speed - 1; s0 small on hard floors, large where the ground shears under the wheel, as in
// Janosi-Hanamoto's soil model), so a wheel near its traction limit slips much, one on a wet or loose patch
// (mu lower) spins while the other wheel of its side takes the load. The scrubbing wheels' sideways friction is
// mu N / sqrt(1 + (L/B)^2): the friction circle shared with the longitudinal force the turn itself needs. The two
// wheels of a side are driven with one voltage; a DC motor's speed drops linearly with its load (speed-torque line), so
// the wheel that pushes less turns faster: the front-rear wheel speed difference that the thesis's classifier sees
// (thesis 3.3, Table 3.1). Units: forces are given as fractions of the nominal wheel load N0 = m g / 4.
#pragma once

#include <array>

namespace rescue_sim {

// A floor: rubber wheels on it. Presets in surfacePreset(); scenario files name one or give the numbers.
struct Surface {
  double friction = 0.8;             // peak traction coefficient mu (dry concrete 0.8, wet tiles 0.35)
  double rolling_resistance = 0.02;  // c_rr: resisting force / wheel load (hard floor 0.02, rubble 0.12)
  double patchiness = 0.05;          // relative std of mu from place to place (puddles, loose sheets)
  double patch_length = 0.5;         // m, correlation length of those patches along a wheel's track
  double slip_constant = 0.05;       // s0: slip ratio at which traction reaches 63 % of mu N (hard floor 0.05)
};

// What one wheel stands on now.
struct WheelContact {
  double friction = 0.8;
  double rolling_resistance = 0.02;
  double slip_constant = 0.05;
};
// "dry_concrete", "wet_floor", "loose_debris", "paper_sheets", "steel_plate", "sand"; false if the name is unknown.
bool surfacePreset(const char* name, Surface* surface);

struct WheelGroundOptions {
  double wheel_base = 0.36;         // m, left-right wheel distance B
  double axle_distance = 0.26;      // m, front-rear wheel distance L
  double com_height = 0.12;         // m, centre of mass above the ground h
  double motor_speed_drop = 0.6;    // m/s of wheel speed lost per unit of load N0 (DC motor speed-torque line)
  double scrub_speed = 0.02;        // m/s of sideways wheel speed at which scrubbing friction is fully developed
  double reference_speed = 0.05;    // m/s, least ground speed in the slip ratio's denominator (turning on the spot)
  double max_traction_use = 0.995;  // beyond this share of a side's traction the demand is clipped
};

struct WheelGroundResult {
  std::array<double, 4> wheel_speed{};  // m/s, surface speed of each wheel (LF, RF, LR, RR)
  std::array<double, 4> slip{};         // slip ratio (wheel speed - ground speed) / max(|ground speed|, v_ref)
  std::array<double, 4> traction{};     // longitudinal force, fraction of N0 (+ pushes forward)
  std::array<double, 4> load{};         // normal load, fraction of N0
  bool clipped = false;                 // a side needed more than it could get (the body could not follow)
};

// v: forward speed (m/s), omega: yaw rate (rad/s, + left), accel: forward acceleration (m/s^2); the floor under each
// wheel (LF, RF, LR, RR).
WheelGroundResult solveWheelGround(const WheelGroundOptions& o, double v, double omega, double accel,
                                   const std::array<WheelContact, 4>& contact);

}  // namespace rescue_sim
