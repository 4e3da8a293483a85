#include "rescue_sim/scenario.h"

#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace rescue_sim {
namespace {

std::string dirOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

struct Ctx {
  std::string file;
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw std::runtime_error("scenario " + file + ": " + where + ": " + what);
  }
};

template <typename T>
void get(const YAML::Node& n, const char* key, T* out, const Ctx& c, const std::string& where) {
  if (!n[key]) return;
  try {
    *out = n[key].as<T>();
  } catch (const std::exception& e) {
    c.fail(where + "." + key, e.what());
  }
}

Rect rect(const YAML::Node& n, const Ctx& c, const std::string& where) {
  if (!n["x"] || !n["y"]) c.fail(where, "needs x: [x0, x1] and y: [y0, y1]");
  Rect r;
  try {
    const auto x = n["x"].as<std::vector<double>>();
    const auto y = n["y"].as<std::vector<double>>();
    if (x.size() != 2 || y.size() != 2 || x[1] <= x[0] || y[1] <= y[0]) c.fail(where, "x and y must be [min, max] with min < max");
    r.x0 = x[0]; r.x1 = x[1]; r.y0 = y[0]; r.y1 = y[1];
  } catch (const YAML::Exception& e) {
    c.fail(where, e.what());
  }
  return r;
}

LaserSpec laser(const YAML::Node& n, LaserSpec l, const Ctx& c, const std::string& w) {
  get(n, "name", &l.name, c, w);
  get(n, "range_max", &l.range_max, c, w);
  get(n, "range_min", &l.range_min, c, w);
  get(n, "fov", &l.fov, c, w);
  get(n, "beams", &l.beams, c, w);
  get(n, "rate", &l.rate, c, w);
  get(n, "range_sigma", &l.range_sigma, c, w);
  get(n, "dropout_probability", &l.dropout_probability, c, w);
  get(n, "x", &l.x, c, w);
  get(n, "y", &l.y, c, w);
  get(n, "z", &l.z, c, w);
  get(n, "pitch", &l.pitch, c, w);
  if (l.beams < 2 || !(l.range_max > l.range_min) || !(l.rate > 0)) c.fail(w, "needs beams >= 2, range_max > range_min, rate > 0");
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

}  // namespace

std::vector<LaserSpec> defaultLasers(AgentSpec::Type type) {
  std::vector<LaserSpec> v;
  if (type == AgentSpec::PEDESTRIAN) return v;
  v.push_back(LaserSpec());
  if (type == AgentSpec::LURKER) {
    LaserSpec t;
    t.name = "scan_tilt";
    t.z = 0.45;
    t.x = 0.2;
    t.pitch = 35.0 * M_PI / 180.0;
    v.push_back(t);
  }
  return v;
}

Scenario loadScenario(const std::string& yaml_path) {
  Ctx c{yaml_path};
  YAML::Node y;
  try {
    y = YAML::LoadFile(yaml_path);
  } catch (const std::exception& e) {
    c.fail("file", e.what());
  }
  Scenario s;
  get(y, "name", &s.name, c, "");
  if (!y["map"]) c.fail("map", "missing (path of a map_server YAML, relative to the scenario)");
  s.map_yaml = y["map"].as<std::string>();
  if (!s.map_yaml.empty() && s.map_yaml[0] != '/') s.map_yaml = dirOf(yaml_path) + "/" + s.map_yaml;
  get(y, "seed", &s.seed, c, "");
  get(y, "duration", &s.duration, c, "");
  get(y, "start_time", &s.start_time, c, "");
  get(y, "tag_memory_bytes", &s.tag_memory_bytes, c, "");
  get(y, "tag_block_size", &s.tag_block_size, c, "");
  if (!(s.duration > 0)) c.fail("duration", "must be > 0");
  if (y["station"] && !y["station"].IsSequence()) c.fail("station", "must be [x, y]");
  if (s.tag_block_size <= 0 || s.tag_memory_bytes <= 0 || s.tag_memory_bytes % s.tag_block_size)
    c.fail("tag_memory_bytes", "must be a positive multiple of tag_block_size");
  if (const YAML::Node g = y["geo_origin"]) {
    get(g, "latitude", &s.geo_origin.latitude, c, "geo_origin");
    get(g, "longitude", &s.geo_origin.longitude, c, "geo_origin");
    get(g, "altitude", &s.geo_origin.altitude, c, "geo_origin");
  }
  if (const YAML::Node st = y["station"]) {
    const auto p = st.as<std::vector<double>>();
    if (p.size() != 2) c.fail("station", "must be [x, y]");
    s.station_x = p[0];
    s.station_y = p[1];
    s.has_station = true;
  }
  int k = 0;
  for (const YAML::Node& h : y["heights"]) {
    const std::string w = "heights[" + std::to_string(k++) + "]";
    HeightPrimitive p;
    const Rect r = rect(h, c, w);
    p.x0 = r.x0; p.x1 = r.x1; p.y0 = r.y0; p.y1 = r.y1;
    std::string type = "ramp", axis = "x";
    get(h, "type", &type, c, w);
    get(h, "axis", &axis, c, w);
    if (type == "ramp") p.type = HeightPrimitive::RAMP;
    else if (type == "stairs") p.type = HeightPrimitive::STAIRS;
    else if (type == "step_field") p.type = HeightPrimitive::STEP_FIELD;
    else if (type == "box") p.type = HeightPrimitive::BOX;
    else c.fail(w + ".type", "'" + type + "' is not ramp, stairs, step_field or box");
    if (axis != "x" && axis != "y" && axis != "-x" && axis != "-y") c.fail(w + ".axis", "must be x, y, -x or -y");
    p.descending = axis[0] == '-';
    p.axis = axis.back() == 'x' ? 0 : 1;
    get(h, "rise", &p.rise, c, w);
    get(h, "step_height", &p.step_height, c, w);
    get(h, "block_size", &p.block_size, c, w);
    get(h, "max_height", &p.max_height, c, w);
    get(h, "seed", &p.seed, c, w);
    s.heights.push_back(p);
  }
  k = 0;
  for (const YAML::Node& z : y["slippery"]) {
    const std::string w = "slippery[" + std::to_string(k++) + "]";
    SlipperyZone sz;
    sz.area = rect(z, c, w);
    get(z, "slip_ratio_sigma", &sz.slip_ratio_sigma, c, w);
    s.slippery.push_back(sz);
  }
  k = 0;
  for (const YAML::Node& z : y["magnetic"]) {
    const std::string w = "magnetic[" + std::to_string(k++) + "]";
    MagneticZone mz;
    mz.area = rect(z, c, w);
    get(z, "heading_bias", &mz.heading_bias, c, w);
    s.magnetic.push_back(mz);
  }
  if (const YAML::Node r = y["radio"]) {
    get(r, "tx_power_dbm", &s.radio.tx_power_dbm, c, "radio");
    get(r, "path_loss_at_1m_db", &s.radio.path_loss_at_1m_db, c, "radio");
    get(r, "path_loss_exponent", &s.radio.path_loss_exponent, c, "radio");
    get(r, "wall_attenuation_db", &s.radio.wall_attenuation_db, c, "radio");
    get(r, "sensitivity_dbm", &s.radio.sensitivity_dbm, c, "radio");
    get(r, "max_range", &s.radio.max_range, c, "radio");
  }
  if (const YAML::Node n = y["noise"]) {
    get(n, "wheel_sigma_d", &s.noise.wheel_sigma_d, c, "noise");
    get(n, "slip_correlation_time", &s.noise.slip_correlation_time, c, "noise");
    get(n, "ticks_per_meter", &s.noise.ticks_per_meter, c, "noise");
    get(n, "wheel_base", &s.noise.wheel_base, c, "noise");
    get(n, "imu_yaw_sigma", &s.noise.imu_yaw_sigma, c, "noise");
    get(n, "imu_tilt_sigma", &s.noise.imu_tilt_sigma, c, "noise");
    get(n, "imu_gyro_sigma", &s.noise.imu_gyro_sigma, c, "noise");
    get(n, "imu_accel_sigma", &s.noise.imu_accel_sigma, c, "noise");
    get(n, "compass_sigma", &s.noise.compass_sigma, c, "noise");
  }
  if (const YAML::Node r = y["rates"]) {
    get(r, "step", &s.rates.step, c, "rates");
    get(r, "imu", &s.rates.imu, c, "rates");
    get(r, "encoders", &s.rates.encoders, c, "rates");
    get(r, "rfid", &s.rates.rfid, c, "rates");
    get(r, "ground_truth", &s.rates.ground_truth, c, "rates");
    get(r, "camera", &s.rates.camera, c, "rates");
    get(r, "side_camera", &s.rates.side_camera, c, "rates");
    get(r, "radio", &s.rates.radio, c, "rates");
    get(r, "clock", &s.rates.clock, c, "rates");
    if (!(s.rates.step > 0)) c.fail("rates.step", "must be > 0");
  }
  if (const YAML::Node r = y["camera"]) {
    get(r, "enabled", &s.camera.enabled, c, "camera");
    get(r, "color_width", &s.camera.color_width, c, "camera");
    get(r, "color_height", &s.camera.color_height, c, "camera");
    get(r, "thermal_width", &s.camera.thermal_width, c, "camera");
    get(r, "thermal_height", &s.camera.thermal_height, c, "camera");
    get(r, "fov", &s.camera.fov, c, "camera");
    get(r, "height", &s.camera.height, c, "camera");
    get(r, "wall_height", &s.camera.wall_height, c, "camera");
    get(r, "side_enabled", &s.camera.side_enabled, c, "camera");
    get(r, "side_width", &s.camera.side_width, c, "camera");
    get(r, "side_height", &s.camera.side_height, c, "camera");
    get(r, "side_fov", &s.camera.side_fov, c, "camera");
    get(r, "side_mount_height", &s.camera.side_mount_height, c, "camera");
    get(r, "side_pitch", &s.camera.side_pitch, c, "camera");
    get(r, "max_range", &s.camera.max_range, c, "camera");
  }
  k = 0;
  for (const YAML::Node& t : y["tags"]) {
    const std::string w = "tags[" + std::to_string(k++) + "]";
    TagSpec ts;
    get(t, "uid", &ts.uid, c, w);
    get(t, "x", &ts.x, c, w);
    get(t, "y", &ts.y, c, w);
    if (ts.uid.empty()) c.fail(w, "needs a uid");
    s.tags.push_back(ts);
  }
  k = 0;
  for (const YAML::Node& v : y["victims"]) {
    const std::string w = "victims[" + std::to_string(k) + "]";
    VictimSpec vs;
    vs.id = static_cast<uint32_t>(k++ + 1);
    get(v, "id", &vs.id, c, w);
    get(v, "x", &vs.x, c, w);
    get(v, "y", &vs.y, c, w);
    get(v, "temperature", &vs.temperature, c, w);
    get(v, "skin", &vs.skin, c, w);
    get(v, "face", &vs.face, c, w);
    get(v, "motion", &vs.motion, c, w);
    get(v, "sound", &vs.sound, c, w);
    s.victims.push_back(vs);
  }
  k = 0;
  for (const YAML::Node& f : y["fakes"]) {
    const std::string w = "fakes[" + std::to_string(k++) + "]";
    FakeSpec fs;
    std::string type = "heat";
    get(f, "type", &type, c, w);
    if (type == "heat") fs.type = FakeSpec::HEAT;
    else if (type == "face") fs.type = FakeSpec::FACE;
    else if (type == "motion") fs.type = FakeSpec::MOTION;
    else c.fail(w + ".type", "'" + type + "' is not heat, face or motion");
    get(f, "x", &fs.x, c, w);
    get(f, "y", &fs.y, c, w);
    get(f, "temperature", &fs.temperature, c, w);
    s.fakes.push_back(fs);
  }
  k = 0;
  for (const YAML::Node& a : y["agents"]) {
    const std::string w = "agents[" + std::to_string(k++) + "]";
    AgentSpec as;
    get(a, "name", &as.name, c, w);
    if (as.name.empty() || as.name.find('/') != std::string::npos) c.fail(w + ".name", "needs a name without '/'");
    std::string type = "zerg";
    get(a, "type", &type, c, w);
    if (type == "zerg") as.type = AgentSpec::ZERG;
    else if (type == "lurker") as.type = AgentSpec::LURKER;
    else if (type == "pedestrian") as.type = AgentSpec::PEDESTRIAN;
    else c.fail(w + ".type", "'" + type + "' is not zerg, lurker or pedestrian");
    if (as.type == AgentSpec::PEDESTRIAN) {
      as.speed = as.step_length * as.step_frequency;
      as.turn_rate = 2.0;
      as.max_acceleration = 1.5;
    }
    if (a["start"]) {
      const auto st = a["start"].as<std::vector<double>>();
      if (st.size() != 3) c.fail(w + ".start", "must be [x, y, theta]");
      as.x = st[0]; as.y = st[1]; as.theta = st[2];
    }
    for (const YAML::Node& p : a["route"]) {
      const auto xy = p.as<std::vector<double>>();
      if (xy.size() != 2) c.fail(w + ".route", "waypoints are [x, y]");
      as.route.emplace_back(xy[0], xy[1]);
    }
    get(a, "loop_route", &as.loop_route, c, w);
    get(a, "speed", &as.speed, c, w);
    get(a, "turn_rate", &as.turn_rate, c, w);
    get(a, "max_acceleration", &as.max_acceleration, c, w);
    if (!(as.max_acceleration > 0)) c.fail(w + ".max_acceleration", "must be > 0");
    get(a, "tags", &as.tags_in_releaser, c, w);
    get(a, "tag_drop_distance", &as.tag_drop_distance, c, w);
    get(a, "step_length", &as.step_length, c, w);
    get(a, "step_frequency", &as.step_frequency, c, w);
    get(a, "step_impact", &as.step_impact, c, w);
    if (as.type == AgentSpec::PEDESTRIAN && !a["speed"]) as.speed = as.step_length * as.step_frequency;
    as.lasers = defaultLasers(as.type);
    if (const YAML::Node l = a["lasers"]) {
      as.lasers.clear();
      int li = 0;
      for (const YAML::Node& ln : l) {
        const std::string lw = w + ".lasers[" + std::to_string(li++) + "]";
        std::string model = "hokuyo";
        get(ln, "model", &model, c, lw);
        LaserSpec base;
        if (model == "sick_s300") base = sickS300();
        else if (model == "hokuyo_tilted") base = defaultLasers(AgentSpec::LURKER)[1];
        else if (model != "hokuyo") c.fail(lw + ".model", "'" + model + "' is not hokuyo, hokuyo_tilted or sick_s300");
        as.lasers.push_back(laser(ln, base, c, lw));
      }
    }
    s.agents.push_back(as);
  }
  if (s.agents.empty()) c.fail("agents", "the scenario has no agent");
  return s;
}

}  // namespace rescue_sim
