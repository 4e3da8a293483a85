#include "rescue_sim/simulator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace rescue_sim {

// Rotation body -> map, R = Rz(yaw) Ry(pitch) Rx(roll) (REP 103 signs).
void rotationMatrix(const Pose3D& p, double r[3][3]) {
  const double cy = std::cos(p.yaw), sy = std::sin(p.yaw), cp = std::cos(p.pitch), sp = std::sin(p.pitch),
               cr = std::cos(p.roll), sr = std::sin(p.roll);
  const double m[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                          {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                          {-sp, cp * sr, cp * cr}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = m[i][j];
}

namespace {

constexpr double kGravity = 9.80665;

double wrap(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

// Independent, reproducible random streams per agent and purpose.
std::mt19937_64 stream(uint64_t seed, uint64_t agent, uint64_t purpose) {
  std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32), static_cast<uint32_t>(agent),
                    static_cast<uint32_t>(purpose)};
  return std::mt19937_64(seq);
}

// Normal deviates by Box-Muller on the raw engine, so that the numbers do not depend on the standard library's
// distribution implementation.
double gauss(std::mt19937_64& rng) {
  const double u1 = (static_cast<double>(rng() >> 11) + 1.0) * (1.0 / 9007199254740993.0);
  const double u2 = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); }

void rotate(const Pose3D& p, const double in[3], double out[3]) {
  double r[3][3];
  rotationMatrix(p, r);
  for (int i = 0; i < 3; ++i) out[i] = r[i][0] * in[0] + r[i][1] * in[1] + r[i][2] * in[2];
}
void rotateInverse(const Pose3D& p, const double in[3], double out[3]) {
  double r[3][3];
  rotationMatrix(p, r);
  for (int i = 0; i < 3; ++i) out[i] = r[0][i] * in[0] + r[1][i] * in[1] + r[2][i] * in[2];
}

std::string tagUid(size_t agent, int counter) {
  // ISO 15693 UIDs start with E0, then the manufacturer code (07 = Texas Instruments, as on the thesis's tags).
  char buf[17];
  std::snprintf(buf, sizeof(buf), "E007%04X%08X", static_cast<unsigned>(agent + 1) & 0xFFFF,
                static_cast<unsigned>(counter));
  return buf;
}

}  // namespace

struct Simulator::AgentState {
  AgentSpec spec;
  size_t index = 0;
  AgentTruth truth;
  std::vector<std::pair<double, double>> path;   // planned waypoints still to visit
  size_t route_next = 0;                         // index in spec.route of the next scenario waypoint
  std::pair<double, double> segment_goal{0, 0};  // the scenario waypoint (or goal) the current path leads to
  double blocked_since = -1.0;                   // s of sim time since the agent has been blocked, -1 if moving
  bool route_done = false;
  double cmd_v = 0, cmd_omega = 0, cmd_until = -1;  // external velocity command
  double accel = 0.0;                               // m/s^2 forward, last step
  // Wheels (Zerg): accumulated measured distance per wheel, the friction patch each wheel is on (unit Gauss-Markov
  // state over the distance it travelled) and the slip the contact model gave last step (ground truth).
  double wheel_distance[4] = {0, 0, 0, 0};
  double wheel_distance_at_last_output[4] = {0, 0, 0, 0};
  double patch_state[4] = {0, 0, 0, 0};
  double slip_ratio[4] = {0, 0, 0, 0};
  bool slipping = false;
  double last_wheel_stamp = 0.0;
  // Lurker
  int8_t left_track = 0, right_track = 0;
  int8_t cmd_left = 0, cmd_right = 0, front_flipper_cmd = 0, rear_flipper_cmd = 0;
  double tracks_until = -1.0;
  double front_flipper = 0.0, rear_flipper = 0.0;  // rad
  // Pedestrian gait phase in steps (integer part = steps taken).
  double gait_phase = 0.0;
  // RFID releaser
  int tags_left = 0;
  int tags_dropped = 0;
  double distance_at_last_drop = 0.0;
  std::mt19937_64 rng_motion, rng_laser, rng_imu, rng_wheels;
};

Simulator::Simulator(const Scenario& scenario, const OccupancyMap& map) : scenario_(scenario), map_(map) {
  map_.setUnknownIsFree(scenario_.unknown_is_free);
  for (const VictimSpec& v : scenario_.victims) scan_discs_.push_back({v.x, v.y, kVictimScanRadius});
  for (const FakeSpec& f : scenario_.fakes)
    if (fakeScanRadius(f.type) > 0.0) scan_discs_.push_back({f.x, f.y, fakeScanRadius(f.type)});
  for (const HeightPrimitive& p : scenario_.heights) heights_.add(p);
  // One planner per planning clearance (the inflated grid is computed once for each): robots and walkers by default.
  for (const AgentSpec& a : scenario_.agents)
    if (!planners_.count(a.planning_clearance))
      planners_[a.planning_clearance].reset(new PathPlanner(map_, a.planning_clearance));
  clearance_ = clearanceField(map_);
  for (const TagSpec& t : scenario_.tags) {
    Tag tag;
    tag.uid = t.uid;
    tag.x = t.x;
    tag.y = t.y;
    tag.memory.assign(scenario_.tag_memory_bytes, 0);
    tags_.push_back(tag);
  }
  for (size_t i = 0; i < scenario_.agents.size(); ++i) {
    std::unique_ptr<AgentState> a(new AgentState);
    a->spec = scenario_.agents[i];
    a->index = i;
    a->truth.pose.x = a->spec.x;
    a->truth.pose.y = a->spec.y;
    a->truth.pose.yaw = wrap(a->spec.theta);
    a->tags_left = a->spec.tags_in_releaser;
    a->rng_motion = stream(scenario_.seed, i, 1);
    a->rng_laser = stream(scenario_.seed, i, 2);
    a->rng_imu = stream(scenario_.seed, i, 3);
    a->rng_wheels = stream(scenario_.seed, i, 4);
    if (map_.solid(a->spec.x, a->spec.y))
      throw std::runtime_error("scenario: agent " + a->spec.name + " starts inside an obstacle");
    settleOnTerrain(*a);
    agents_.push_back(std::move(a));
  }
}

Simulator::~Simulator() = default;

const PathPlanner& Simulator::plannerFor(const AgentState& a) const { return *planners_.at(a.spec.planning_clearance); }

double Simulator::clearance(double x, double y) const {
  const int i = map_.cellX(x), j = map_.cellY(y);
  return map_.inside(i, j) ? clearance_[static_cast<size_t>(j) * map_.width() + i] : 0.0;
}

double Simulator::elapsed() const { return steps_ * scenario_.rates.step; }
double Simulator::time() const { return scenario_.start_time + elapsed(); }
size_t Simulator::agentCount() const { return agents_.size(); }
const AgentSpec& Simulator::agentSpec(size_t i) const { return agents_.at(i)->spec; }
const AgentTruth& Simulator::agentTruth(size_t i) const { return agents_.at(i)->truth; }
int Simulator::tagsRemaining(size_t i) const { return agents_.at(i)->tags_left; }
int Simulator::agentIndex(const std::string& name) const {
  for (size_t i = 0; i < agents_.size(); ++i)
    if (agents_[i]->spec.name == name) return static_cast<int>(i);
  return -1;
}

bool Simulator::due(double rate) const {
  if (!(rate > 0)) return false;
  const int64_t period = std::max<int64_t>(1, std::llround(1.0 / (rate * scenario_.rates.step)));
  return steps_ % period == 0;
}

void Simulator::commandVelocity(size_t i, double v, double omega, double duration) {
  AgentState& a = *agents_.at(i);
  a.cmd_v = v;
  a.cmd_omega = omega;
  a.cmd_until = elapsed() + duration;
}

void Simulator::commandLurker(size_t i, int left, int right, int front, int rear, double duration) {
  AgentState& a = *agents_.at(i);
  auto sign = [](int v) -> int8_t { return v > 0 ? 1 : v < 0 ? -1 : 0; };
  a.cmd_left = sign(left);
  a.cmd_right = sign(right);
  a.front_flipper_cmd = sign(front);
  a.rear_flipper_cmd = sign(rear);
  a.tracks_until = elapsed() + duration;
}

bool Simulator::commandGoal(size_t i, double x, double y) {
  AgentState& a = *agents_.at(i);
  const PathPlanner& planner = plannerFor(a);
  auto p = planner.plan(a.truth.pose.x, a.truth.pose.y, x, y);
  if (p.empty()) return false;
  a.path = p;
  a.segment_goal = {x, y};
  a.route_done = true;  // the goal replaces the rest of the scenario route
  return true;
}

void Simulator::settleOnTerrain(AgentState& a) const {
  Pose3D& p = a.truth.pose;
  p.z = heights_.height(p.x, p.y);
  double gx, gy;
  heights_.gradient(p.x, p.y, a.spec.radius, &gx, &gy);  // the slope under the footprint
  if (a.spec.type == AgentSpec::PEDESTRIAN) {
    p.pitch = p.roll = 0.0;  // a walker keeps the torso upright
    return;
  }
  const double forward = gx * std::cos(p.yaw) + gy * std::sin(p.yaw);
  const double left = -gx * std::sin(p.yaw) + gy * std::cos(p.yaw);
  p.pitch = -std::atan(forward);
  p.roll = std::atan(left);
}

// What the agent wants to do this step: a commanded twist, or the next move along its route.
Simulator::Motion Simulator::desiredMotion(AgentState& a, double dt) {
  Motion m;
  m.commanded = a.cmd_until >= elapsed();
  if (m.commanded) {
    m.v = a.cmd_v;
    m.omega = a.cmd_omega;
    return m;
  }
  Pose3D& p = a.truth.pose;
  const AgentSpec& spec = a.spec;
  // Next target: planned path first, then the scenario route (planned segment by segment).
  while (a.path.empty() && !a.route_done) {
    if (a.route_next >= spec.route.size()) {
      if (spec.loop_route && !spec.route.empty())
        a.route_next = 0;
      else {
        a.route_done = true;
        break;
      }
    }
    const auto& w = spec.route[a.route_next++];
    a.segment_goal = w;
    a.path = plannerFor(a).plan(p.x, p.y, w.first, w.second);
    if (a.path.empty())
      std::fprintf(stderr, "rescue_sim: %s cannot reach waypoint (%.2f, %.2f); skipped\n", spec.name.c_str(), w.first,
                   w.second);
  }
  if (a.path.empty()) return m;
  const auto& t = a.path.front();
  const double dx = t.first - p.x, dy = t.second - p.y, dist = std::hypot(dx, dy);
  // Corners of a planned path are passed loosely, a scenario waypoint (the last of a segment) closely.
  if (dist < (a.path.size() > 1 ? spec.corner_tolerance : spec.waypoint_tolerance)) {
    a.path.erase(a.path.begin());
    return m;
  }
  const double err = wrap(std::atan2(dy, dx) - p.yaw);
  m.heading_error = err;
  m.omega = std::max(-spec.turn_rate, std::min(spec.turn_rate, spec.heading_gain * err));
  // Slow down in proportion to the heading error and turn on the spot when far off, so that corners are taken
  // inside the planner's clearance.
  m.v = spec.speed * std::max(0.0, 1.0 - std::abs(err) / spec.slowdown_angle);
  m.v = std::min(m.v, dist / dt);
  // Brake in time for a waypoint that must be reached exactly (the last of a segment).
  if (a.path.size() == 1) m.v = std::min(m.v, std::sqrt(2.0 * spec.max_acceleration * dist));
  return m;
}

// The Lurker's relays: each track fully forward, stopped or backward; the motion they give.
void Simulator::driveRelays(AgentState& a, Motion* m) const {
  const AgentSpec& spec = a.spec;
  const double half_base = 0.5 * scenario_.noise.wheel_base;
  auto quantise = [&](double side_speed) -> int8_t {
    const double deadband = spec.relay_deadband * spec.speed;
    return side_speed > deadband ? 1 : side_speed < -deadband ? -1 : 0;
  };
  if (a.tracks_until >= elapsed()) {
    a.left_track = a.cmd_left;
    a.right_track = a.cmd_right;
  } else if (m->commanded) {
    a.left_track = quantise(m->v - m->omega * half_base);
    a.right_track = quantise(m->v + m->omega * half_base);
  } else if (m->v == 0.0 && m->omega == 0.0) {
    a.left_track = a.right_track = 0;
  } else if (std::abs(m->heading_error) > spec.relay_spin_angle) {  // relays cannot steer gently: spin when far off,
    a.left_track = m->heading_error > 0 ? -1 : 1;
    a.right_track = -a.left_track;
  } else if (std::abs(m->heading_error) > spec.relay_pivot_angle) {  // pivot around the stopped inner track when a
    a.left_track = m->heading_error > 0 ? 0 : 1;                     // little off,
    a.right_track = m->heading_error > 0 ? 1 : 0;
  } else {  // and drive straight when on course
    a.left_track = a.right_track = m->v < 0 ? -1 : 1;
  }
  if (a.left_track != a.right_track && a.left_track != 0 && a.right_track != 0) {
    m->v = 0.0;
  } else if (a.left_track != a.right_track) {
    // One side stopped: pivot around it at half speed.
    m->v = 0.5 * spec.speed * (a.left_track + a.right_track);
  } else {
    m->v = spec.speed * a.left_track;
  }
  m->omega = spec.speed * (a.right_track - a.left_track) / (2.0 * half_base);
}

void Simulator::moveFlippers(AgentState& a, double dt) const {
  const double step = a.spec.flipper_rate * dt, lim = a.spec.flipper_limit;
  a.front_flipper = std::max(-lim, std::min(lim, a.front_flipper + step * a.front_flipper_cmd));
  a.rear_flipper = std::max(-lim, std::min(lim, a.rear_flipper + step * a.rear_flipper_cmd));
}

// Moves the agent unless its footprint would go deeper into an obstacle: an agent touching a wall may still move
// away from it, and one that grazes an obstacle slides past it (up to two slide steps off its heading), as a real
// robot would. Returns false if it could not move.
bool Simulator::stepPosition(AgentState& a, double v, double dt) const {
  Pose3D& p = a.truth.pose;
  if (v == 0.0) return true;
  const double here = clearance(p.x, p.y);
  const double k = a.spec.slide_step;
  for (double slide : {0.0, k, -k, 2.0 * k, -2.0 * k}) {
    const double step = v * std::cos(slide) * dt;  // only the forward share of the speed
    const double qx = p.x + step * std::cos(p.yaw + slide), qy = p.y + step * std::sin(p.yaw + slide);
    const double there = clearance(qx, qy);
    if (there >= a.spec.radius || there >= here) {
      p.x = qx;
      p.y = qy;
      return true;
    }
  }
  return false;
}

// Wedged against clutter: back out towards the most open direction, then plan again from there to the segment's
// goal; give the waypoint up after stuck_give_up seconds.
void Simulator::recoverFromStuck(AgentState& a) {
  const Pose3D& p = a.truth.pose;
  if (a.blocked_since < 0) a.blocked_since = elapsed();
  if (a.path.empty()) return;
  if (elapsed() - a.blocked_since > a.spec.stuck_give_up) {
    std::fprintf(stderr, "rescue_sim: %s is stuck at (%.2f, %.2f); skipping waypoint (%.2f, %.2f)\n",
                 a.spec.name.c_str(), p.x, p.y, a.segment_goal.first, a.segment_goal.second);
    a.path.clear();
    a.blocked_since = -1.0;
    return;
  }
  const double r = a.spec.escape_distance;
  double best_range = -1.0, ex = p.x, ey = p.y;
  for (int k = 0; k < 16; ++k) {
    const double ang = k * M_PI / 8;
    const double qx = p.x + r * std::cos(ang), qy = p.y + r * std::sin(ang);
    const double c = clearance(qx, qy);
    if (c > best_range && map_.raycast(p.x, p.y, ang, r) >= r) {
      best_range = c;
      ex = qx;
      ey = qy;
    }
  }
  auto replanned = plannerFor(a).plan(ex, ey, a.segment_goal.first, a.segment_goal.second);
  if (!replanned.empty()) {
    a.path = replanned;
    if (best_range > 0.0) a.path.insert(a.path.begin(), {ex, ey});
  }
}

// Zerg wheels: each wheel's speed from the wheel-ground contact model (wheel_ground.h) on the floor under that
// wheel, plus encoder noise. The body's motion is the commanded one; the model says what it costs each wheel.
void Simulator::turnWheels(AgentState& a, double v, double omega, double dt) {
  const Pose3D& p = a.truth.pose;
  WheelGroundOptions o = scenario_.wheels;
  o.wheel_base = scenario_.noise.wheel_base;
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  std::array<WheelContact, 4> contact;
  for (int w = 0; w < 4; ++w) {
    // Where this wheel touches the floor: front pair ahead by L/2, left side by B/2 (LF, RF, LR, RR).
    const double fx = (w < 2 ? 0.5 : -0.5) * o.axle_distance, fy = (w % 2 == 0 ? 0.5 : -0.5) * o.wheel_base;
    const double wx = p.x + c * fx - s * fy, wy = p.y + s * fx + c * fy;
    const Surface* floor = &scenario_.ground;
    for (const SlipperyZone& z : scenario_.slippery)
      if (z.area.contains(wx, wy)) floor = &z.surface;
    const double ground_travel = std::abs(v + (w % 2 == 0 ? -0.5 : 0.5) * omega * o.wheel_base) * dt;
    const double phi = std::exp(-ground_travel / floor->patch_length);
    a.patch_state[w] = phi * a.patch_state[w] + std::sqrt(1.0 - phi * phi) * gauss(a.rng_wheels);
    contact[w].friction = floor->friction * std::max(0.1, 1.0 + floor->patchiness * a.patch_state[w]);
    contact[w].rolling_resistance = floor->rolling_resistance;
    contact[w].slip_constant = floor->slip_constant;
  }
  const WheelGroundResult g = solveWheelGround(o, v, omega, a.accel, contact);
  // Ground truth "slipping": the distance the wheels report (their mean, as the odometry takes it) is off the body's
  // by more than slip_threshold. A skid turn's outer and inner slips mostly cancel in it; a spinning wheel does not.
  const double mean_speed = 0.25 * (g.wheel_speed[0] + g.wheel_speed[1] + g.wheel_speed[2] + g.wheel_speed[3]);
  a.slipping = std::abs(mean_speed - v) > scenario_.slip_threshold * std::max(std::abs(v), o.reference_speed) &&
               std::abs(v) + std::abs(omega) > 1e-6;
  for (int w = 0; w < 4; ++w) {
    a.slip_ratio[w] = g.slip[w];
    const double travel = g.wheel_speed[w] * dt;
    // Variance sigma_d^2 per metre of travel (thesis 3.3), per wheel.
    const double noise = scenario_.noise.wheel_sigma_d * std::sqrt(std::abs(travel)) * gauss(a.rng_wheels);
    a.wheel_distance[w] += travel + noise;
  }
}

void Simulator::moveAgent(AgentState& a, double dt) {
  Motion m = desiredMotion(a, dt);
  if (a.spec.type == AgentSpec::LURKER) driveRelays(a, &m);
  // Bodies have inertia: the forward speed changes by at most max_acceleration per second (no IMU spikes from
  // instantaneous starts and stops).
  const double dv = a.spec.max_acceleration * dt;
  double v = std::max(a.truth.v - dv, std::min(a.truth.v + dv, m.v));
  if (a.spec.type == AgentSpec::LURKER) moveFlippers(a, dt);
  if (!stepPosition(a, v, dt)) {
    v = 0.0;
    if (!m.commanded)
      recoverFromStuck(a);
    else if (a.blocked_since < 0)
      a.blocked_since = elapsed();
  } else if (v != 0.0) {
    a.blocked_since = -1.0;
  }
  Pose3D& p = a.truth.pose;
  a.accel = (v - a.truth.v) / dt;
  p.yaw = wrap(p.yaw + m.omega * dt);
  a.truth.v = v;
  a.truth.omega = m.omega;
  a.truth.distance += std::abs(v) * dt;
  settleOnTerrain(a);
  if (a.spec.type == AgentSpec::ZERG) turnWheels(a, v, m.omega, dt);
  if (a.spec.type == AgentSpec::PEDESTRIAN && a.spec.step_length > 0)
    a.gait_phase += std::abs(v) * dt / a.spec.step_length;
  // Automatic tag drops along the route.
  if (a.spec.tag_drop_distance > 0 && a.tags_left > 0 &&
      (a.tags_dropped == 0 || a.truth.distance - a.distance_at_last_drop >= a.spec.tag_drop_distance) &&
      std::abs(v) > 0.0) {
    pending_drops_.push_back(a.index);
  }
}

Simulator::DeployResult Simulator::deployTag(size_t i, SimSink* sink) {
  AgentState& a = *agents_.at(i);
  DeployResult r;
  if (a.tags_left <= 0) {
    r.message = "releaser of " + a.spec.name + " is empty";
    return r;
  }
  Tag t;
  t.uid = tagUid(i, ++a.tags_dropped);
  // The tag falls from the releaser (its URDF mount) straight down.
  const Pose3D& p = a.truth.pose;
  const Mount& rel = a.spec.tag_releaser;
  t.x = p.x + rel.x * std::cos(p.yaw) - rel.y * std::sin(p.yaw);
  t.y = p.y + rel.x * std::sin(p.yaw) + rel.y * std::cos(p.yaw);
  t.dropped_by = a.spec.name;
  t.memory.assign(scenario_.tag_memory_bytes, 0);
  tags_.push_back(t);
  --a.tags_left;
  a.distance_at_last_drop = a.truth.distance;
  r.success = true;
  r.uid = t.uid;
  r.remaining = a.tags_left;
  if (sink) sink->tagDropped(TagDropOut{a.spec.name, time(), t.uid, t.x, t.y});
  return r;
}

bool Simulator::tagInReach(size_t i, const Tag& tag) const {
  const AgentState& a = *agents_.at(i);
  const Pose3D& p = a.truth.pose;
  const Mount& ant = a.spec.rfid_antenna;
  const double ax = p.x + ant.x * std::cos(p.yaw) - ant.y * std::sin(p.yaw),
               ay = p.y + ant.x * std::sin(p.yaw) + ant.y * std::cos(p.yaw);
  const double dx = tag.x - ax, dy = tag.y - ay;
  if (a.spec.type == AgentSpec::PEDESTRIAN) return dx * dx + dy * dy <= 0.30 * 0.30;
  // Robot antenna: a 20 x 15 cm rectangle under its mount (the URDF's rfid_antenna; nominally the robot's centre).
  const double fx = dx * std::cos(p.yaw + ant.yaw) + dy * std::sin(p.yaw + ant.yaw);
  const double fy = -dx * std::sin(p.yaw + ant.yaw) + dy * std::cos(p.yaw + ant.yaw);
  return std::abs(fx) <= 0.10 && std::abs(fy) <= 0.075;
}

bool Simulator::readTag(size_t i, const std::string& uid, int offset, int length, std::vector<uint8_t>* out,
                        std::string* message) const {
  for (const Tag& t : tags_) {
    if (t.uid != uid) continue;
    if (!tagInReach(i, t)) {
      *message = "tag " + uid + " is out of reader range";
      return false;
    }
    const int cap = static_cast<int>(t.memory.size());
    if (length == 0) length = cap - offset;
    if (offset < 0 || offset % scenario_.tag_block_size || length < 0 || offset + length > cap) {
      *message = "read outside the tag memory or not block aligned";
      return false;
    }
    out->assign(t.memory.begin() + offset, t.memory.begin() + offset + length);
    return true;
  }
  *message = "no tag " + uid;
  return false;
}

bool Simulator::writeTag(size_t i, const std::string& uid, int offset, const std::vector<uint8_t>& data, int* written,
                         std::string* message) {
  for (Tag& t : tags_) {
    if (t.uid != uid) continue;
    if (!tagInReach(i, t)) {
      *message = "tag " + uid + " is out of reader range";
      return false;
    }
    const int bs = scenario_.tag_block_size;
    const int padded = static_cast<int>((data.size() + bs - 1) / bs * bs);
    if (offset < 0 || offset % bs || offset + padded > static_cast<int>(t.memory.size())) {
      *message = "write outside the tag memory or not block aligned";
      return false;
    }
    std::fill(t.memory.begin() + offset, t.memory.begin() + offset + padded, 0);
    std::copy(data.begin(), data.end(), t.memory.begin() + offset);
    *written = padded;
    return true;
  }
  *message = "no tag " + uid;
  return false;
}

Pose3D Simulator::sensorPose(const AgentState& a, double x, double y, double z) const {
  const double in[3] = {x, y, z};
  double out[3];
  rotate(a.truth.pose, in, out);
  Pose3D s = a.truth.pose;
  s.x += out[0];
  s.y += out[1];
  s.z += out[2];
  return s;
}

double Simulator::castBeam3D(const Pose3D& s, double beam, double pitch_down, double yaw, double max_range) const {
  // Beam direction in the sensor frame, pitched down about its y axis, turned by the mount's yaw, then into the map
  // frame (mount R = Rz(yaw) Ry(pitch)).
  const double pitched[3] = {std::cos(beam) * std::cos(pitch_down), std::sin(beam),
                             -std::cos(beam) * std::sin(pitch_down)};
  const double local[3] = {std::cos(yaw) * pitched[0] - std::sin(yaw) * pitched[1],
                           std::sin(yaw) * pitched[0] + std::cos(yaw) * pitched[1], pitched[2]};
  double d[3];
  rotate(s, local, d);
  const double step = 0.5 * map_.resolution();
  const double top = heights_.maxHeight();
  auto hit = [&](double t) {
    const double x = s.x + t * d[0], y = s.y + t * d[1], z = s.z + t * d[2];
    return map_.solid(x, y) || (z <= top && z <= heights_.height(x, y));
  };
  if (hit(0.0)) return 0.0;
  double prev = 0.0;
  for (double t = step; t <= max_range; t += step) {
    if (hit(t)) {
      double lo = prev, hi = t;  // refine the surface crossing
      for (int k = 0; k < 8; ++k) {
        const double mid = 0.5 * (lo + hi);
        (hit(mid) ? hi : lo) = mid;
      }
      return hi;
    }
    prev = t;
  }
  return max_range;
}

double Simulator::planarRange(double x, double y, double theta, double max_range) const {
  double r = map_.raycast(x, y, theta, max_range);
  const double dx = std::cos(theta), dy = std::sin(theta);
  for (const auto& d : scan_discs_) {
    const double ox = d[0] - x, oy = d[1] - y, along = ox * dx + oy * dy;
    const double off2 = ox * ox + oy * oy - along * along;
    if (along > 0.0 && off2 < d[2] * d[2]) r = std::min(r, along - std::sqrt(d[2] * d[2] - off2));
  }
  return r;
}

void Simulator::emitLaser(AgentState& a, const LaserSpec& spec, SimSink& sink) {
  LaserScanOut out;
  out.agent = a.spec.name;
  out.spec = &spec;
  out.stamp = time();
  out.ranges.resize(spec.beams);
  const Pose3D s = sensorPose(a, spec.x, spec.y, spec.z);
  const double inc = spec.fov / (spec.beams - 1);
  const bool planar = spec.pitch == 0.0;
  for (int k = 0; k < spec.beams; ++k) {
    const double beam = -0.5 * spec.fov + k * inc;
    const double r = planar ? planarRange(s.x, s.y, s.yaw + spec.yaw + beam, spec.range_max)
                            : castBeam3D(s, beam, spec.pitch, spec.yaw, spec.range_max);
    const double noise = spec.range_sigma * gauss(a.rng_laser);
    const bool dropout = uniform(a.rng_laser) < spec.dropout_probability;
    // REP 117: a beam that failed (glass, a black surface) is NaN, one with nothing within range +inf. A failed beam
    // says nothing about the space along it; +inf would let mappers clear free space through the wall it hit.
    if (dropout)
      out.ranges[k] = std::numeric_limits<float>::quiet_NaN();
    else if (r >= spec.range_max)
      out.ranges[k] = std::numeric_limits<float>::infinity();
    else
      out.ranges[k] = static_cast<float>(std::max(spec.range_min, r + noise));
  }
  sink.laser(out);
}

void Simulator::emitImu(AgentState& a, SimSink& sink) {
  const NoiseOptions& n = scenario_.noise;
  ImuOut o;
  o.agent = a.spec.name;
  o.stamp = time();
  const Pose3D& p = a.truth.pose;
  for (const MagneticZone& z : scenario_.magnetic)
    if (z.area.contains(p.x, p.y)) o.magnetic_bias += z.heading_bias;
  const double yaw_sigma = a.spec.type == AgentSpec::PEDESTRIAN ? n.compass_sigma : n.imu_yaw_sigma;
  o.yaw = wrap(p.yaw + o.magnetic_bias + yaw_sigma * gauss(a.rng_imu));
  o.pitch = p.pitch + n.imu_tilt_sigma * gauss(a.rng_imu);
  o.roll = p.roll + n.imu_tilt_sigma * gauss(a.rng_imu);
  o.gyro[0] = n.imu_gyro_sigma * gauss(a.rng_imu);
  o.gyro[1] = n.imu_gyro_sigma * gauss(a.rng_imu);
  o.gyro[2] = a.truth.omega + n.imu_gyro_sigma * gauss(a.rng_imu);
  // Specific force: body acceleration minus gravity, in the body frame.
  double acc_body[3] = {a.accel, a.truth.v * a.truth.omega, 0.0};
  if (a.spec.type == AgentSpec::PEDESTRIAN && a.truth.v > 0.0) {
    // Gait: a heel-strike impulse at each step (phase crossing an integer), a smaller push-off half a step later,
    // and a forward surge, so that step detection on the vertical axis sees one clear peak per step.
    const double frac = a.gait_phase - std::floor(a.gait_phase);
    // Heel strikes at whole phases; none at the very start (phase 0 is standing, not a strike).
    const double impact = (a.gait_phase >= 0.5 ? std::exp(-0.5 * std::pow(frac / 0.06, 2)) : 0.0) +
                          std::exp(-0.5 * std::pow((frac - 1.0) / 0.06, 2));
    const double push = 0.35 * std::exp(-0.5 * std::pow((frac - 0.5) / 0.1, 2));
    acc_body[2] += a.spec.step_impact * (impact + push - 0.35 * 0.25);  // about zero mean over a step
    acc_body[0] += 0.8 * std::sin(2.0 * M_PI * frac);
  }
  double gravity_body[3];
  const double g_world[3] = {0.0, 0.0, kGravity};
  rotateInverse(p, g_world, gravity_body);
  for (int k = 0; k < 3; ++k) o.accel[k] = acc_body[k] + gravity_body[k] + n.imu_accel_sigma * gauss(a.rng_imu);
  sink.imu(o);
}

void Simulator::emitWheels(AgentState& a, SimSink& sink) {
  WheelOut o;
  o.agent = a.spec.name;
  o.stamp = time();
  o.ticks_per_meter = scenario_.noise.ticks_per_meter;
  const double dt = o.stamp - a.last_wheel_stamp;
  for (int w = 0; w < 4; ++w) {
    o.ticks[w] = static_cast<int32_t>(std::floor(a.wheel_distance[w] * o.ticks_per_meter));
    o.velocity[w] =
        a.last_wheel_stamp > 0 && dt > 0 ? (a.wheel_distance[w] - a.wheel_distance_at_last_output[w]) / dt : 0.0;
    a.wheel_distance_at_last_output[w] = a.wheel_distance[w];
  }
  o.slipping = a.slipping;
  for (int w = 0; w < 4; ++w) o.slip_ratio[w] = a.slip_ratio[w];
  a.last_wheel_stamp = o.stamp;
  sink.wheels(o);
}

void Simulator::emitRfid(AgentState& a, SimSink& sink) {
  for (const Tag& t : tags_) {
    if (!tagInReach(a.index, t)) continue;
    sink.rfid(RfidOut{a.spec.name, time(), t.uid, t.dropped_by == a.spec.name});
  }
}

void Simulator::emitRadio(SimSink& sink) {
  struct Node {
    std::string name;
    double x, y;
  };
  std::vector<Node> nodes;
  const double sx = scenario_.has_station ? scenario_.station_x : scenario_.agents.front().x;
  const double sy = scenario_.has_station ? scenario_.station_y : scenario_.agents.front().y;
  nodes.push_back({"station", sx, sy});
  for (const auto& a : agents_) nodes.push_back({a->spec.name, a->truth.pose.x, a->truth.pose.y});
  std::vector<RadioLinkOut> links;
  const RadioOptions& r = scenario_.radio;
  for (size_t i = 0; i < nodes.size(); ++i) {
    for (size_t j = i + 1; j < nodes.size(); ++j) {
      RadioLinkOut l;
      l.a = nodes[i].name;
      l.b = nodes[j].name;
      l.distance = std::hypot(nodes[i].x - nodes[j].x, nodes[i].y - nodes[j].y);
      l.walls = map_.wallsBetween(nodes[i].x, nodes[i].y, nodes[j].x, nodes[j].y);
      l.signal_dbm = r.tx_power_dbm - r.path_loss_at_1m_db -
                     10.0 * r.path_loss_exponent * std::log10(std::max(1.0, l.distance)) -
                     l.walls * r.wall_attenuation_db;
      l.connected = l.distance <= r.max_range && l.signal_dbm >= r.sensitivity_dbm;
      links.push_back(l);
    }
  }
  sink.radio(time(), links);
}

void Simulator::step(SimSink& sink) {
  const double dt = scenario_.rates.step;
  if (steps_ == 0) {
    // Initial outputs at t = start.
    for (auto& a : agents_) sink.truth(TruthOut{a->spec.name, time(), a->truth});
  }
  ++steps_;
  for (auto& a : agents_) moveAgent(*a, dt);
  for (size_t i : pending_drops_) deployTag(i, &sink);
  pending_drops_.clear();
  if (due(scenario_.rates.clock)) sink.clock(time());
  for (auto& a : agents_) {
    AgentState& s = *a;
    if (due(scenario_.rates.ground_truth)) sink.truth(TruthOut{s.spec.name, time(), s.truth});
    if (due(scenario_.rates.imu)) emitImu(s, sink);
    if (s.spec.type == AgentSpec::ZERG && due(scenario_.rates.encoders)) emitWheels(s, sink);
    if (s.spec.type == AgentSpec::LURKER && due(scenario_.rates.encoders))
      sink.lurker(LurkerStateOut{s.spec.name, time(), s.left_track, s.right_track, s.front_flipper, s.rear_flipper});
    if (due(scenario_.rates.rfid)) emitRfid(s, sink);
    for (const LaserSpec& l : s.spec.lasers)
      if (due(l.rate)) emitLaser(s, l, sink);
    if (scenario_.camera.enabled && sink.wantsImages() && s.spec.type != AgentSpec::PEDESTRIAN &&
        due(scenario_.rates.camera)) {
      sink.image(renderColor(s.index));
      sink.image(renderThermal(s.index));
    }
    if (scenario_.camera.side_enabled && sink.wantsSideImages() && s.spec.type == AgentSpec::LURKER &&
        due(scenario_.rates.side_camera))
      sink.image(renderSide(s.index));
  }
  if (due(scenario_.rates.radio)) emitRadio(sink);
}

}  // namespace rescue_sim
