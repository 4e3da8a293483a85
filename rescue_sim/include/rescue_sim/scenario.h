// A simulation scenario: map, layers, agents with routes, and the parameters of every sensor and noise model.
// Loaded from YAML (scenarios/*.yaml; format in doc/scenario_format.md). ROS-free.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "rescue_sim/map.h"
#include "rescue_sim/wheel_ground.h"

namespace rescue_sim {

struct Rect {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // m, map frame
  bool contains(double x, double y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

// A patch of floor that differs from the scenario's ground (wet tiles, debris, paper, steel plates): the wheels'
// slip follows from it (wheel_ground.h). Named "slippery" in scenario files.
struct SlipperyZone {
  Rect area;
  Surface surface;
};

struct MagneticZone {
  Rect area;
  double heading_bias = 0.35;  // rad added to the compass/IMU yaw inside the zone
};

struct RadioOptions {
  double tx_power_dbm = 20.0;        // dBm
  double path_loss_at_1m_db = 40.0;  // dB, free-space loss at 1 m (2.4 GHz)
  double path_loss_exponent = 2.0;   // free space
  double wall_attenuation_db = 8.0;  // dB per wall crossed
  double sensitivity_dbm = -85.0;    // dBm, weakest signal that still carries a link
  double max_range = 60.0;           // m, no link beyond this distance whatever the signal
};

struct TagSpec {
  std::string uid;  // upper-case hex
  double x = 0, y = 0;
};

struct VictimSpec {
  uint32_t id = 0;
  double x = 0, y = 0;
  double temperature = 36.5;  // deg C of the body surface seen by the thermal camera
  bool skin = true;           // skin visible to the colour camera
  bool face = true;           // face visible
  bool motion = true;         // moves (waving)
  bool sound = true;          // calls for help
  // Pose in the camera images: the body drawn upright (sitting against rubble) or lying, rolled by angle in the
  // image plane (rad, 0 = head up; lying defaults to pi/2), its lower part hidden behind rubble by occlusion (0..1).
  bool lying = false;
  double angle = 0.0;
  double occlusion = 0.0;
};

// Evidence that is no victim (thesis 7.3.2's negatives): a radiator (heat), a printed face (poster), a moving
// object (curtain), a heat blanket, a laptop power supply, skin-coloured wood, a cup of hot coffee.
struct FakeSpec {
  enum Type { HEAT, FACE, MOTION, BLANKET, POWER_SUPPLY, WOOD, CUP } type = HEAT;
  double x = 0, y = 0;
  double temperature = -1.0;  // deg C; < 0: the type's default (radiator 60, blanket 33, power supply 45, cup 55)
  double angle = 0.0;         // rad, roll in the image plane
};
const char* fakeTypeName(FakeSpec::Type type);
// Footprints the planar laser sees (m): a victim's body, a fake's (0: above the scan plane, e.g. a poster or a cup).
constexpr double kVictimScanRadius = 0.3;
double fakeScanRadius(FakeSpec::Type type);
double defaultFakeTemperature(FakeSpec::Type type);

// A sensor's pose in base_link (m, rad; R = Rz(yaw) Ry(pitch) Rx(roll), as URDF's rpy). The defaults below are
// rescue_description's nominal mounts; the simulator node replaces them with the agent's URDF (applyDescription).
struct Mount {
  double x = 0, y = 0, z = 0;
  double roll = 0, pitch = 0, yaw = 0;
};

struct LaserSpec {
  std::string name = "scan";           // topic and frame suffix
  double range_max = 4.0;              // m (Hokuyo URG-04LX)
  double range_min = 0.02;             // m
  double fov = 4.18879;                // rad: 240 deg
  int beams = 683;                     // URG-04LX: 2 pi / 1024 increments over 240 deg
  double rate = 10.0;                  // Hz
  double range_sigma = 0.01;           // m, Gaussian range noise
  double dropout_probability = 0.002;  // chance that a beam returns nothing (glass, black surfaces)
  double x = 0.1, y = 0.0, z = 0.3;    // m, mount in base_link (from the robot's URDF)
  double pitch = 0.0;                  // rad, positive = tilted down: the URDF mount's pitch plus the tilt
  double yaw = 0.0;                    // rad, the URDF mount's heading (0: looking ahead)
  double tilt = 0.0;                   // rad, the tilt servo's angle (the URDF's <frame>_joint; 35 deg for the
                                       // elevation laser), scenario key "tilt"
};

struct AgentSpec {
  enum Type { ZERG, LURKER, PEDESTRIAN } type = ZERG;
  std::string name;
  double x = 0, y = 0, theta = 0;                // m, rad: start pose in map
  enum Mode { ROUTE, EXPLORE } mode = ROUTE;     // explore: no route, driven by cmd_vel (rescue_explore)
  std::vector<std::pair<double, double>> route;  // waypoints, m
  bool loop_route = false;                       // start over at the first waypoint after the last
  double speed = 0.3;                            // m/s cruise (pedestrian: step_length x step_frequency)
  double turn_rate = 0.8;                        // rad/s maximal turn rate
  double max_acceleration = 1.0;                 // m/s^2 (robots 1.0, walkers 1.5 unless set)
  std::vector<LaserSpec> lasers;
  // Sensor mounts (rescue_description's nominal ones until applyDescription sets the agent's URDF).
  Mount imu{0.0, 0.0, 0.15};
  Mount rfid_antenna{0.0, 0.0, 0.02};
  Mount tag_releaser{0.0, 0.0, 0.12};
  Mount camera_color{0.15, 0.0, 0.5};
  Mount camera_thermal{0.15, 0.0, 0.5};
  Mount camera_side{0.0, 0.15, 0.3, 0.0, 0.6, 0.5 * M_PI};  // the Lurker's: looking left, pitched down
  // RFID
  int tags_in_releaser = 0;        // tags the agent can drop
  double tag_drop_distance = 0.0;  // m between automatic drops along the route; 0 = only on request
  // Pedestrian gait
  double step_length = 0.7;     // m
  double step_frequency = 1.8;  // Hz
  double step_impact = 4.0;     // m/s^2, peak of the vertical acceleration impulse at heel strike
  // How the agent follows its route (Simulator::moveAgent). Walkers get their own defaults (defaultsFor).
  double radius = 0.2;               // m, collision footprint (walkers 0.15)
  double planning_clearance = 0.35;  // m kept from walls by its planned paths (walkers 0.3): more than the
                                     // radius, so that tracking errors do not scrape the walls
  double corner_tolerance = 0.15;    // m: a corner of a planned path counts as passed this close
  double waypoint_tolerance = 0.04;  // m: a scenario waypoint (the end of a segment) is reached this close, so
                                     // that tags placed on waypoints pass under every agent's antenna
  double heading_gain = 2.0;         // 1/s: commanded turn rate per rad of heading error (capped at turn_rate)
  double slowdown_angle = 0.6;       // rad of heading error at which the speed drops to 0 (turn on the spot)
  double slide_step = 0.5;           // rad: grazing an obstacle, the agent slides up to 2 steps off its heading
  double stuck_give_up = 10.0;       // s wedged before the waypoint is given up
  double escape_distance = 0.3;      // m backed out towards the most open direction when wedged
  // Lurker: relays drive each track fully forward, stopped or backward.
  double relay_deadband = 0.05;     // fraction of the speed below which a side's command means stop
  double relay_spin_angle = 0.3;    // rad of heading error above which it spins on the spot
  double relay_pivot_angle = 0.03;  // rad above which it pivots around the stopped inner track
  double flipper_rate = 0.5;        // rad/s of the flipper motors
  double flipper_limit = M_PI / 2;  // rad, either way
};
// An agent of `type` with its type's defaults (sensors, speed, footprint).
AgentSpec defaultsFor(AgentSpec::Type type);

struct NoiseOptions {
  double wheel_sigma_d = 0.00816;    // m/sqrt(m): encoder distance noise without slip (thesis 3.3)
  double ticks_per_meter = 20000.0;  // encoder resolution
  double wheel_base = 0.36;          // m, left-right wheel distance of the Zerg
  double imu_yaw_sigma = 0.0087;     // rad, white noise on the IMU yaw (0.5 deg)
  double imu_tilt_sigma = 0.0035;    // rad, on roll and pitch
  double imu_gyro_sigma = 0.005;     // rad/s
  double imu_accel_sigma = 0.05;     // m/s^2
  double compass_sigma = 0.035;      // rad, pedestrian compass heading noise (2 deg)
};

struct RateOptions {
  double step = 0.01;          // s, physics step
  double imu = 100.0;          // Hz
  double encoders = 20.0;      // Hz
  double rfid = 5.0;           // Hz, inventory rate of the reader
  double ground_truth = 50.0;  // Hz
  double camera = 2.0;         // Hz, colour and thermal images
  double side_camera = 10.0;   // Hz, the Lurker's side camera (visual odometry)
  double radio = 1.0;          // Hz
  double clock = 100.0;        // Hz, /clock publication
};

struct CameraOptions {
  bool enabled = true;
  int color_width = 320, color_height = 240;
  int thermal_width = 160, thermal_height = 120;
  double fov = 1.047;        // rad, horizontal (60 deg)
  double wall_height = 2.2;  // m
  double max_range = 8.0;    // m
  // Side camera of the Lurker for visual odometry (thesis 3.4): looks to the left, pitched down onto the rubble-
  // textured floor and walls beside the robot, so translation shows up as horizontal flow. Mono8.
  bool side_enabled = true;
  int side_width = 320, side_height = 240;
  double side_fov = 1.047;  // rad, horizontal (its mount is the URDF's camera_side)
  // Victims and fakes are textured from photographs in texture_dir (faces/*.png, coffee.png); empty: the package's
  // textures/ directory. Sensor noise (grey levels, standard deviation) and blur (px, Gaussian sigma; 0 = none).
  std::string texture_dir;
  double color_noise = 3.0;
  double thermal_noise = 1.0;
  double blur = 0.6;
};

struct GeoOrigin {
  double latitude = 47.99;  // deg WGS84 of map (0, 0)
  double longitude = 7.85;  // deg
  double altitude = 280.0;  // m
};

struct Scenario {
  std::string name;
  std::string map_yaml;          // absolute path after loading
  bool unknown_is_free = false;  // the map's unknown cells are open ground (default: solid, as a laser map's are)
  uint64_t seed = 1;
  double duration = 60.0;  // s of sim time
  double start_time =
      1767225600.0;          // s since the Unix epoch at sim start (2026-01-01T00:00:00Z); ROS time 0 is invalid
  bool has_station = false;  // radio base station (command post); default: the first agent's start
  double station_x = 0.0, station_y = 0.0;  // m
  GeoOrigin geo_origin;
  std::vector<HeightPrimitive> heights;
  std::vector<SlipperyZone> slippery;
  Surface ground;                // the floor outside the slippery zones (dry concrete)
  WheelGroundOptions wheels;     // Zerg wheel-ground contact (its wheel_base comes from noise.wheel_base)
  double slip_threshold = 0.05;  // ground truth "slipping": the wheels' mean speed off the body's by more (ratio)
  std::vector<MagneticZone> magnetic;
  RadioOptions radio;
  std::vector<TagSpec> tags;
  std::vector<VictimSpec> victims;
  std::vector<FakeSpec> fakes;
  std::vector<AgentSpec> agents;
  NoiseOptions noise;
  RateOptions rates;
  CameraOptions camera;
  int tag_memory_bytes = 256;  // 2048 bit, as on the thesis's tags
  int tag_block_size = 4;      // bytes per ISO 15693 block
};

// Throws std::runtime_error naming the file and the offending key on any error.
Scenario loadScenario(const std::string& yaml_path);

// The default sensors of each agent type (Hokuyo horizontal; the Lurker also the 35-degree elevation laser).
std::vector<LaserSpec> defaultLasers(AgentSpec::Type type);

}  // namespace rescue_sim
