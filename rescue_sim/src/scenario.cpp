#include "rescue_sim/scenario.h"

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "rescue_common/parameters.h"
#include "rescue_common/team.h"

namespace rescue_sim {

const char* fakeTypeName(FakeSpec::Type type) {
  static const char* names[] = {"heat", "face", "motion", "blanket", "power_supply", "wood", "cup"};
  return names[type];
}

double fakeScanRadius(FakeSpec::Type type) {
  switch (type) {
    case FakeSpec::HEAT: return 0.3;
    case FakeSpec::MOTION: return 0.25;
    case FakeSpec::BLANKET: return 0.4;
    case FakeSpec::POWER_SUPPLY: return 0.08;
    case FakeSpec::WOOD: return 0.3;
    default: return 0.0;  // a poster on the wall, a cup on a table
  }
}

double defaultFakeTemperature(FakeSpec::Type type) {
  switch (type) {
    case FakeSpec::HEAT: return 60.0;
    case FakeSpec::BLANKET: return 33.0;
    case FakeSpec::POWER_SUPPLY: return 45.0;
    case FakeSpec::CUP: return 55.0;
    default: return 20.0;  // room temperature
  }
}
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string dirOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

// Reads one scenario file; every error names the file, the line, the key and the reason.
struct Reader {
  std::string file;

  std::string at(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    return m.line >= 0 ? file + ":" + std::to_string(m.line + 1) : file;
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& where, const std::string& what) const {
    throw std::runtime_error("scenario " + at(n) + ": " + where + ": " + what);
  }
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw std::runtime_error("scenario " + file + ": " + where + ": " + what);
  }

  // A map whose keys are all known: a misspelt key would otherwise be ignored silently.
  void keys(const YAML::Node& n, const std::string& where, const std::vector<std::string>& allowed) const {
    if (!n.IsMap()) fail(n, where, "must be a map");
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
      const std::string near = rescue_common::nearestName(k, allowed);
      fail(kv.first, where.empty() ? k : where + "." + k,
           "unknown key" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
    }
  }

  template <typename T>
  void get(const YAML::Node& n, const char* key, T* out, const std::string& where) const {
    const YAML::Node v = n[key];
    if (!v) return;
    try {
      *out = v.as<T>();
    } catch (const YAML::Exception&) { fail(v, name(where, key), "cannot be read as " + std::string(typeName<T>())); }
  }
  // A number, finite and within [lo, hi] (strictly above lo when open).
  void number(const YAML::Node& n, const char* key, double* out, const std::string& where, double lo = -kInf,
              double hi = kInf, bool open = false) const {
    const YAML::Node v = n[key];
    if (!v) return;
    double x;
    try {
      x = v.as<double>();
    } catch (const YAML::Exception&) { fail(v, name(where, key), "is not a number"); }
    if (!std::isfinite(x)) fail(v, name(where, key), "must be a finite number");
    if (open ? !(x > lo) : !(x >= lo))
      fail(v, name(where, key), "must be " + std::string(open ? "> " : ">= ") + str(lo));
    if (!(x <= hi)) fail(v, name(where, key), "must be <= " + str(hi));
    *out = x;
  }
  void integer(const YAML::Node& n, const char* key, int* out, const std::string& where, int lo, int hi) const {
    const YAML::Node v = n[key];
    if (!v) return;
    int x;
    try {
      x = v.as<int>();
    } catch (const YAML::Exception&) { fail(v, name(where, key), "is not an integer"); }
    if (x < lo || x > hi)
      fail(v, name(where, key), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    *out = x;
  }
  // A list of `size` finite numbers (any size if size < 0).
  std::vector<double> numbers(const YAML::Node& v, const std::string& where, int size) const {
    if (!v.IsSequence()) fail(v, where, "must be a list of numbers");
    std::vector<double> out;
    for (const YAML::Node& e : v) {
      double x;
      try {
        x = e.as<double>();
      } catch (const YAML::Exception&) { fail(e, where, "holds something that is not a number"); }
      if (!std::isfinite(x)) fail(e, where, "holds a value that is not a finite number");
      out.push_back(x);
    }
    if (size >= 0 && static_cast<int>(out.size()) != size)
      fail(v, where, "must hold " + std::to_string(size) + " numbers");
    return out;
  }
  const YAML::Node& sequence(const YAML::Node& v, const std::string& where) const {
    if (v && !v.IsSequence()) fail(v, where, "must be a list");
    return v;
  }

  static std::string name(const std::string& where, const char* key) { return where.empty() ? key : where + "." + key; }
  static std::string str(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", x);
    return b;
  }
  template <typename T>
  static const char* typeName() {
    if (std::is_same<T, bool>::value) return "true or false";
    if (std::is_same<T, std::string>::value) return "a string";
    return "an integer";
  }
};

Rect rect(const YAML::Node& n, const Reader& r, const std::string& where) {
  if (!n["x"] || !n["y"]) r.fail(n, where, "needs x: [x0, x1] and y: [y0, y1]");
  const auto x = r.numbers(n["x"], where + ".x", 2), y = r.numbers(n["y"], where + ".y", 2);
  if (x[1] <= x[0] || y[1] <= y[0]) r.fail(n, where, "x and y must be [min, max] with min < max");
  Rect out;
  out.x0 = x[0], out.x1 = x[1], out.y0 = y[0], out.y1 = y[1];
  return out;
}

// A floor: a preset by name (surface: wet_floor), each number of it overridable.
void surface(const YAML::Node& n, const Reader& r, const std::string& where, Surface* out) {
  if (n["surface"]) {
    std::string name;
    r.get(n, "surface", &name, where);
    if (!surfacePreset(name.c_str(), out))
      r.fail(n["surface"], where + ".surface",
             "'" + name + "' is not dry_concrete, wet_floor, loose_debris, paper_sheets, steel_plate or sand");
  }
  r.number(n, "friction", &out->friction, where, 0.0, 5.0, true);
  r.number(n, "rolling_resistance", &out->rolling_resistance, where, 0.0, 1.0);
  r.number(n, "patchiness", &out->patchiness, where, 0.0, 5.0);
  r.number(n, "patch_length", &out->patch_length, where, 0.0, 100.0, true);
  r.number(n, "slip_constant", &out->slip_constant, where, 0.0, 10.0, true);
}

LaserSpec laser(const YAML::Node& n, LaserSpec l, const Reader& r, const std::string& w) {
  for (const char* moved : {"x", "y", "z", "pitch"})
    if (n[moved])
      r.fail(n[moved], w + "." + moved,
             "a laser's mount comes from the robot's URDF (rescue_description; a calibration file for a real robot's "
             "measured mounts); the scenario sets only a tilting laser's servo angle, tilt:");
  r.keys(n, w,
         {"model", "name", "range_max", "range_min", "fov", "beams", "rate", "range_sigma", "dropout_probability",
          "tilt"});
  r.get(n, "name", &l.name, w);
  r.number(n, "range_min", &l.range_min, w, 0.0);
  r.number(n, "range_max", &l.range_max, w, l.range_min, kInf, true);
  r.number(n, "fov", &l.fov, w, 0.0, 2.0 * M_PI, true);
  r.integer(n, "beams", &l.beams, w, 2, 100000);
  r.number(n, "rate", &l.rate, w, 0.0, kInf, true);
  r.number(n, "range_sigma", &l.range_sigma, w, 0.0);
  r.number(n, "dropout_probability", &l.dropout_probability, w, 0.0, 1.0);
  if (n["tilt"]) {
    r.number(n, "tilt", &l.tilt, w, -M_PI / 2, M_PI / 2);
    l.pitch = l.tilt;  // on a level mount; applyDescription adds the URDF mount's pitch
  }
  if (!(l.range_max > l.range_min)) r.fail(n, w, "range_max must be > range_min");
  return l;
}

LaserSpec sickS300() {
  LaserSpec l;
  l.name = "scan";
  l.range_max = 30.0;
  l.fov = 4.71239;  // 270 deg
  l.beams = 541;    // 0.5 deg
  l.rate = 10.0;
  l.range_sigma = 0.03;
  return l;
}

AgentSpec agent(const YAML::Node& a, const Reader& r, const std::string& w) {
  r.keys(a, w,
         {"name",
          "type",
          "start",
          "mode",
          "route",
          "loop_route",
          "speed",
          "turn_rate",
          "max_acceleration",
          "tags",
          "tag_drop_distance",
          "step_length",
          "step_frequency",
          "step_impact",
          "lasers",
          "radius",
          "planning_clearance",
          "corner_tolerance",
          "waypoint_tolerance",
          "heading_gain",
          "slowdown_angle",
          "slide_step",
          "stuck_give_up",
          "escape_distance",
          "relay_deadband",
          "relay_spin_angle",
          "relay_pivot_angle",
          "flipper_rate",
          "flipper_limit"});
  // Name, type and start by the team-file rules (rescue_common/team.h): the station reads the same file.
  rescue_common::TeamMember m;
  try {
    m = rescue_common::teamMemberFromYaml(a, "scenario " + r.at(a) + ": " + w);
  } catch (const rescue_common::TeamFileError& e) { throw std::runtime_error(e.what()); }
  AgentSpec as = defaultsFor(m.type == rescue_common::TeamMember::LURKER       ? AgentSpec::LURKER
                             : m.type == rescue_common::TeamMember::PEDESTRIAN ? AgentSpec::PEDESTRIAN
                                                                               : AgentSpec::ZERG);
  as.name = m.name;
  as.x = m.start.x(), as.y = m.start.y(), as.theta = m.start.z();
  int k = 0;
  for (const YAML::Node& p : r.sequence(a["route"], w + ".route")) {
    const auto xy = r.numbers(p, w + ".route[" + std::to_string(k++) + "]", 2);
    as.route.emplace_back(xy[0], xy[1]);
  }
  r.get(a, "loop_route", &as.loop_route, w);
  std::string mode = "route";
  r.get(a, "mode", &mode, w);
  if (mode == "explore")
    as.mode = AgentSpec::EXPLORE;
  else if (mode != "route")
    r.fail(a["mode"], w + ".mode", "must be route or explore, not '" + mode + "'");
  r.number(a, "step_length", &as.step_length, w, 0.0, 3.0, true);
  r.number(a, "step_frequency", &as.step_frequency, w, 0.0, 5.0, true);
  r.number(a, "step_impact", &as.step_impact, w, 0.0);
  if (as.type == AgentSpec::PEDESTRIAN) as.speed = as.step_length * as.step_frequency;
  r.number(a, "speed", &as.speed, w, 0.0, 10.0, true);
  r.number(a, "turn_rate", &as.turn_rate, w, 0.0, 20.0, true);
  r.number(a, "max_acceleration", &as.max_acceleration, w, 0.0, 100.0, true);
  r.integer(a, "tags", &as.tags_in_releaser, w, 0, 10000);
  r.number(a, "tag_drop_distance", &as.tag_drop_distance, w, 0.0);
  // An exploring agent is driven by its explorer through cmd_vel and releases tags by its own policy.
  if (as.mode == AgentSpec::EXPLORE && !as.route.empty())
    r.fail(a["route"], w + ".route", "an agent with mode: explore has no route (its explorer drives it)");
  if (as.mode == AgentSpec::EXPLORE && as.tag_drop_distance > 0.0)
    r.fail(a["tag_drop_distance"], w + ".tag_drop_distance",
           "an agent with mode: explore releases tags by its explorer's policy (deploy_tag), not by distance");
  if (as.mode == AgentSpec::EXPLORE && as.type == AgentSpec::PEDESTRIAN)
    r.fail(a["mode"], w + ".mode", "responders follow their routes; only robots explore");
  r.number(a, "radius", &as.radius, w, 0.0, 5.0, true);
  r.number(a, "planning_clearance", &as.planning_clearance, w, 0.0, 5.0, true);
  r.number(a, "corner_tolerance", &as.corner_tolerance, w, 0.0, 2.0, true);
  r.number(a, "waypoint_tolerance", &as.waypoint_tolerance, w, 0.0, 1.0, true);
  r.number(a, "heading_gain", &as.heading_gain, w, 0.0, 100.0, true);
  r.number(a, "slowdown_angle", &as.slowdown_angle, w, 0.0, M_PI, true);
  r.number(a, "slide_step", &as.slide_step, w, 0.0, M_PI / 2);
  r.number(a, "stuck_give_up", &as.stuck_give_up, w, 0.0, kInf, true);
  r.number(a, "escape_distance", &as.escape_distance, w, 0.0, 5.0, true);
  r.number(a, "relay_deadband", &as.relay_deadband, w, 0.0, 1.0);
  r.number(a, "relay_spin_angle", &as.relay_spin_angle, w, 0.0, M_PI);
  r.number(a, "relay_pivot_angle", &as.relay_pivot_angle, w, 0.0, M_PI);
  r.number(a, "flipper_rate", &as.flipper_rate, w, 0.0, 10.0);
  r.number(a, "flipper_limit", &as.flipper_limit, w, 0.0, M_PI);
  if (const YAML::Node l = a["lasers"]) {
    r.sequence(l, w + ".lasers");
    as.lasers.clear();
    int li = 0;
    for (const YAML::Node& ln : l) {
      const std::string lw = w + ".lasers[" + std::to_string(li++) + "]";
      std::string model = "hokuyo";
      r.get(ln, "model", &model, lw);
      LaserSpec base;
      if (model == "sick_s300")
        base = sickS300();
      else if (model == "hokuyo_tilted")
        base = defaultLasers(AgentSpec::LURKER)[1];
      else if (model != "hokuyo")
        r.fail(ln, lw + ".model", "'" + model + "' is not hokuyo, hokuyo_tilted or sick_s300");
      as.lasers.push_back(laser(ln, base, r, lw));
    }
  }
  return as;
}

}  // namespace

AgentSpec defaultsFor(AgentSpec::Type type) {
  AgentSpec a;
  a.type = type;
  a.lasers = defaultLasers(type);
  if (type == AgentSpec::PEDESTRIAN) {
    a.speed = a.step_length * a.step_frequency;
    a.turn_rate = 2.0;
    a.max_acceleration = 1.5;
    a.radius = 0.15;
    a.planning_clearance = 0.3;
  }
  return a;
}

std::vector<LaserSpec> defaultLasers(AgentSpec::Type type) {
  std::vector<LaserSpec> v;
  if (type == AgentSpec::PEDESTRIAN) return v;
  v.push_back(LaserSpec());
  if (type == AgentSpec::LURKER) {
    LaserSpec t;
    t.name = "scan_tilt";
    t.z = 0.45;
    t.x = 0.2;
    t.tilt = t.pitch = 35.0 * M_PI / 180.0;
    v.push_back(t);
  }
  return v;
}

Scenario loadScenario(const std::string& yaml_path) {
  Reader r{yaml_path};
  YAML::Node y;
  try {
    y = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) { r.fail("file", "cannot be read"); } catch (const YAML::Exception& e) {
    throw std::runtime_error("scenario " + yaml_path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!y.IsMap()) r.fail("file", "a scenario is a map of keys (name, map, agents, ...)");
  r.keys(y, "",
         {"name",
          "map",
          "unknown_is_free",
          "seed",
          "duration",
          "start_time",
          "tag_memory_bytes",
          "tag_block_size",
          "geo_origin",
          "station",
          "heights",
          "slippery",
          "ground",
          "wheels",
          "magnetic",
          "radio",
          "tags",
          "victims",
          "fakes",
          "agents",
          "noise",
          "rates",
          "camera"});
  Scenario s;
  r.get(y, "name", &s.name, "");
  if (!y["map"]) r.fail("map", "missing (path of a map_server YAML, relative to the scenario)");
  r.get(y, "map", &s.map_yaml, "");
  if (!s.map_yaml.empty() && s.map_yaml[0] != '/') s.map_yaml = dirOf(yaml_path) + "/" + s.map_yaml;
  r.get(y, "unknown_is_free", &s.unknown_is_free, "");
  r.get(y, "seed", &s.seed, "");
  r.number(y, "duration", &s.duration, "", 0.0, kInf, true);
  r.number(y, "start_time", &s.start_time, "", 0.0, 4e9, true);
  r.integer(y, "tag_memory_bytes", &s.tag_memory_bytes, "", 1, 65536);
  r.integer(y, "tag_block_size", &s.tag_block_size, "", 1, 256);
  if (s.tag_memory_bytes % s.tag_block_size) r.fail(y, "tag_memory_bytes", "must be a multiple of tag_block_size");
  if (const YAML::Node g = y["geo_origin"]) {
    r.keys(g, "geo_origin", {"latitude", "longitude", "altitude"});
    r.number(g, "latitude", &s.geo_origin.latitude, "geo_origin", -90.0, 90.0);
    r.number(g, "longitude", &s.geo_origin.longitude, "geo_origin", -180.0, 180.0);
    r.number(g, "altitude", &s.geo_origin.altitude, "geo_origin");
  }
  if (const YAML::Node st = y["station"]) {
    const auto p = r.numbers(st, "station", 2);
    s.station_x = p[0];
    s.station_y = p[1];
    s.has_station = true;
  }
  int k = 0;
  for (const YAML::Node& h : r.sequence(y["heights"], "heights")) {
    const std::string w = "heights[" + std::to_string(k++) + "]";
    r.keys(h, w, {"type", "x", "y", "axis", "rise", "step_height", "block_size", "max_height", "seed"});
    HeightPrimitive p;
    const Rect rc = rect(h, r, w);
    p.x0 = rc.x0;
    p.x1 = rc.x1;
    p.y0 = rc.y0;
    p.y1 = rc.y1;
    std::string type = "ramp", axis = "x";
    r.get(h, "type", &type, w);
    r.get(h, "axis", &axis, w);
    if (type == "ramp")
      p.type = HeightPrimitive::RAMP;
    else if (type == "stairs")
      p.type = HeightPrimitive::STAIRS;
    else if (type == "step_field")
      p.type = HeightPrimitive::STEP_FIELD;
    else if (type == "box")
      p.type = HeightPrimitive::BOX;
    else
      r.fail(h["type"], w + ".type", "'" + type + "' is not ramp, stairs, step_field or box");
    if (axis != "x" && axis != "y" && axis != "-x" && axis != "-y")
      r.fail(h["axis"], w + ".axis", "must be x, y, -x or -y");
    p.descending = axis[0] == '-';
    p.axis = axis.back() == 'x' ? 0 : 1;
    r.number(h, "rise", &p.rise, w, 0.0, 10.0);
    r.number(h, "step_height", &p.step_height, w, 0.0, 1.0, true);
    r.number(h, "block_size", &p.block_size, w, 0.0, 10.0, true);
    r.number(h, "max_height", &p.max_height, w, 0.0, 10.0);
    r.get(h, "seed", &p.seed, w);
    s.heights.push_back(p);
  }
  k = 0;
  for (const YAML::Node& z : r.sequence(y["slippery"], "slippery")) {
    const std::string w = "slippery[" + std::to_string(k++) + "]";
    if (z.IsMap() && z["slip_ratio_sigma"])
      r.fail(z["slip_ratio_sigma"], w + ".slip_ratio_sigma",
             "is gone: slip now follows from the surface; give surface: wet_floor, loose_debris, paper_sheets, "
             "steel_plate, sand or dry_concrete, or friction / rolling_resistance / patchiness / patch_length");
    r.keys(z, w,
           {"x", "y", "surface", "friction", "rolling_resistance", "patchiness", "patch_length", "slip_constant"});
    SlipperyZone sz;
    sz.area = rect(z, r, w);
    if (!z["surface"] && !z["friction"] && !z["rolling_resistance"])
      r.fail(z, w, "needs a surface (a preset name) or its friction / rolling_resistance");
    surface(z, r, w, &sz.surface);
    s.slippery.push_back(sz);
  }
  k = 0;
  for (const YAML::Node& z : r.sequence(y["magnetic"], "magnetic")) {
    const std::string w = "magnetic[" + std::to_string(k++) + "]";
    r.keys(z, w, {"x", "y", "heading_bias"});
    MagneticZone mz;
    mz.area = rect(z, r, w);
    r.number(z, "heading_bias", &mz.heading_bias, w, -M_PI, M_PI);
    s.magnetic.push_back(mz);
  }
  if (const YAML::Node n = y["ground"]) {
    r.keys(n, "ground", {"surface", "friction", "rolling_resistance", "patchiness", "patch_length", "slip_constant"});
    surface(n, r, "ground", &s.ground);
  }
  if (const YAML::Node n = y["wheels"]) {
    r.keys(n, "wheels",
           {"axle_distance", "com_height", "motor_speed_drop", "scrub_speed", "reference_speed", "max_traction_use",
            "slip_threshold"});
    r.number(n, "axle_distance", &s.wheels.axle_distance, "wheels", 0.0, 10.0, true);
    r.number(n, "com_height", &s.wheels.com_height, "wheels", 0.0, 10.0);
    r.number(n, "motor_speed_drop", &s.wheels.motor_speed_drop, "wheels", 0.0, 100.0);
    r.number(n, "scrub_speed", &s.wheels.scrub_speed, "wheels", 0.0, 10.0, true);
    r.number(n, "reference_speed", &s.wheels.reference_speed, "wheels", 0.0, 10.0, true);
    r.number(n, "max_traction_use", &s.wheels.max_traction_use, "wheels", 0.0, 0.999999, true);
    r.number(n, "slip_threshold", &s.slip_threshold, "wheels", 0.0, 10.0);
  }
  if (const YAML::Node n = y["radio"]) {
    r.keys(n, "radio",
           {"tx_power_dbm", "path_loss_at_1m_db", "path_loss_exponent", "wall_attenuation_db", "sensitivity_dbm",
            "max_range"});
    r.number(n, "tx_power_dbm", &s.radio.tx_power_dbm, "radio");
    r.number(n, "path_loss_at_1m_db", &s.radio.path_loss_at_1m_db, "radio", 0.0);
    r.number(n, "path_loss_exponent", &s.radio.path_loss_exponent, "radio", 0.0, 10.0, true);
    r.number(n, "wall_attenuation_db", &s.radio.wall_attenuation_db, "radio", 0.0);
    r.number(n, "sensitivity_dbm", &s.radio.sensitivity_dbm, "radio");
    r.number(n, "max_range", &s.radio.max_range, "radio", 0.0, kInf, true);
  }
  if (const YAML::Node n = y["noise"]) {
    r.keys(n, "noise",
           {"wheel_sigma_d", "ticks_per_meter", "wheel_base", "imu_yaw_sigma", "imu_tilt_sigma", "imu_gyro_sigma",
            "imu_accel_sigma", "compass_sigma"});
    r.number(n, "wheel_sigma_d", &s.noise.wheel_sigma_d, "noise", 0.0);
    r.number(n, "ticks_per_meter", &s.noise.ticks_per_meter, "noise", 0.0, 1e7, true);
    r.number(n, "wheel_base", &s.noise.wheel_base, "noise", 0.0, 10.0, true);
    r.number(n, "imu_yaw_sigma", &s.noise.imu_yaw_sigma, "noise", 0.0);
    r.number(n, "imu_tilt_sigma", &s.noise.imu_tilt_sigma, "noise", 0.0);
    r.number(n, "imu_gyro_sigma", &s.noise.imu_gyro_sigma, "noise", 0.0);
    r.number(n, "imu_accel_sigma", &s.noise.imu_accel_sigma, "noise", 0.0);
    r.number(n, "compass_sigma", &s.noise.compass_sigma, "noise", 0.0);
  }
  if (const YAML::Node n = y["rates"]) {
    r.keys(n, "rates", {"step", "imu", "encoders", "rfid", "ground_truth", "camera", "side_camera", "radio", "clock"});
    r.number(n, "step", &s.rates.step, "rates", 0.0, 1.0, true);
    // 0 switches an output off.
    r.number(n, "imu", &s.rates.imu, "rates", 0.0, 10000.0);
    r.number(n, "encoders", &s.rates.encoders, "rates", 0.0, 10000.0);
    r.number(n, "rfid", &s.rates.rfid, "rates", 0.0, 10000.0);
    r.number(n, "ground_truth", &s.rates.ground_truth, "rates", 0.0, 10000.0);
    r.number(n, "camera", &s.rates.camera, "rates", 0.0, 1000.0);
    r.number(n, "side_camera", &s.rates.side_camera, "rates", 0.0, 1000.0);
    r.number(n, "radio", &s.rates.radio, "rates", 0.0, 1000.0);
    r.number(n, "clock", &s.rates.clock, "rates", 0.0, 10000.0);
  }
  if (const YAML::Node n = y["camera"]) {
    for (const char* moved : {"height", "side_mount_height", "side_pitch"})
      if (n[moved])
        r.fail(n[moved], std::string("camera.") + moved,
               "the cameras' mounts come from the robot's URDF (rescue_description: camera_color, camera_thermal, "
               "camera_side)");
    r.keys(n, "camera",
           {"enabled", "color_width", "color_height", "thermal_width", "thermal_height", "fov", "wall_height",
            "max_range", "side_enabled", "side_width", "side_height", "side_fov", "texture_dir", "color_noise",
            "thermal_noise", "blur"});
    r.get(n, "enabled", &s.camera.enabled, "camera");
    r.integer(n, "color_width", &s.camera.color_width, "camera", 1, 10000);
    r.integer(n, "color_height", &s.camera.color_height, "camera", 1, 10000);
    r.integer(n, "thermal_width", &s.camera.thermal_width, "camera", 1, 10000);
    r.integer(n, "thermal_height", &s.camera.thermal_height, "camera", 1, 10000);
    r.number(n, "fov", &s.camera.fov, "camera", 0.0, M_PI, true);
    r.number(n, "wall_height", &s.camera.wall_height, "camera", 0.0, 100.0, true);
    r.number(n, "max_range", &s.camera.max_range, "camera", 0.0, kInf, true);
    r.get(n, "side_enabled", &s.camera.side_enabled, "camera");
    r.get(n, "texture_dir", &s.camera.texture_dir, "camera");
    r.number(n, "color_noise", &s.camera.color_noise, "camera", 0.0, 100.0);
    r.number(n, "thermal_noise", &s.camera.thermal_noise, "camera", 0.0, 100.0);
    r.number(n, "blur", &s.camera.blur, "camera", 0.0, 10.0);
    r.integer(n, "side_width", &s.camera.side_width, "camera", 1, 10000);
    r.integer(n, "side_height", &s.camera.side_height, "camera", 1, 10000);
    r.number(n, "side_fov", &s.camera.side_fov, "camera", 0.0, M_PI, true);
  }
  k = 0;
  std::set<std::string> uids;
  for (const YAML::Node& t : r.sequence(y["tags"], "tags")) {
    const std::string w = "tags[" + std::to_string(k++) + "]";
    r.keys(t, w, {"uid", "x", "y"});
    TagSpec ts;
    r.get(t, "uid", &ts.uid, w);
    if (ts.uid.size() != 16 || ts.uid.find_first_not_of("0123456789ABCDEF") != std::string::npos)
      r.fail(t, w + ".uid", "needs 16 upper-case hex digits (an ISO 15693 UID)");
    if (!uids.insert(ts.uid).second) r.fail(t, w + ".uid", ts.uid + " is listed twice");
    if (!t["x"] || !t["y"]) r.fail(t, w, "needs x and y");
    r.number(t, "x", &ts.x, w);
    r.number(t, "y", &ts.y, w);
    s.tags.push_back(ts);
  }
  k = 0;
  for (const YAML::Node& v : r.sequence(y["victims"], "victims")) {
    const std::string w = "victims[" + std::to_string(k) + "]";
    r.keys(v, w, {"id", "x", "y", "temperature", "skin", "face", "motion", "sound", "lying", "angle", "occlusion"});
    VictimSpec vs;
    vs.id = static_cast<uint32_t>(k++ + 1);
    r.get(v, "id", &vs.id, w);
    if (!v["x"] || !v["y"]) r.fail(v, w, "needs x and y");
    r.number(v, "x", &vs.x, w);
    r.number(v, "y", &vs.y, w);
    r.number(v, "temperature", &vs.temperature, w, -50.0, 100.0);
    r.get(v, "skin", &vs.skin, w);
    r.get(v, "face", &vs.face, w);
    r.get(v, "motion", &vs.motion, w);
    r.get(v, "sound", &vs.sound, w);
    r.get(v, "lying", &vs.lying, w);
    if (vs.lying) vs.angle = M_PI / 2;
    r.number(v, "angle", &vs.angle, w, -2.0 * M_PI, 2.0 * M_PI);
    r.number(v, "occlusion", &vs.occlusion, w, 0.0, 0.9);
    s.victims.push_back(vs);
  }
  k = 0;
  for (const YAML::Node& f : r.sequence(y["fakes"], "fakes")) {
    const std::string w = "fakes[" + std::to_string(k++) + "]";
    r.keys(f, w, {"type", "x", "y", "temperature", "angle"});
    FakeSpec fs;
    std::string type = "heat";
    r.get(f, "type", &type, w);
    bool known = false;
    for (int t = FakeSpec::HEAT; t <= FakeSpec::CUP; ++t)
      if (type == fakeTypeName(static_cast<FakeSpec::Type>(t))) fs.type = static_cast<FakeSpec::Type>(t), known = true;
    if (!known)
      r.fail(f["type"], w + ".type", "'" + type + "' is not heat, face, motion, blanket, power_supply, wood or cup");
    r.number(f, "angle", &fs.angle, w, -2.0 * M_PI, 2.0 * M_PI);
    if (!f["x"] || !f["y"]) r.fail(f, w, "needs x and y");
    r.number(f, "x", &fs.x, w);
    r.number(f, "y", &fs.y, w);
    r.number(f, "temperature", &fs.temperature, w, -50.0, 1000.0);
    s.fakes.push_back(fs);
  }
  k = 0;
  std::set<std::string> names;
  for (const YAML::Node& a : r.sequence(y["agents"], "agents")) {
    const std::string w = "agents[" + std::to_string(k++) + "]";
    AgentSpec as = agent(a, r, w);
    if (!names.insert(as.name).second) r.fail(a, w + ".name", as.name + " is listed twice");
    s.agents.push_back(as);
  }
  if (s.agents.empty()) r.fail("agents", "the scenario has no agent");
  return s;
}

}  // namespace rescue_sim
