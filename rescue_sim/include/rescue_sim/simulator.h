// The simulation engine: agents moving through the world, their sensors, RFID tags with memory and radio links.
// Deterministic: the same scenario and seed give the same outputs, bit for bit. ROS-free: outputs go to a SimSink.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "rescue_sim/map.h"
#include "rescue_sim/scenario.h"

namespace rescue_sim {

struct Pose3D {
  double x = 0, y = 0, z = 0;           // m, map frame
  double yaw = 0, pitch = 0, roll = 0;  // rad (REP 103: pitch > 0 is nose down, roll > 0 is left side up)
};

// Rotation body -> map of an attitude (or a mount's rpy), R = Rz(yaw) Ry(pitch) Rx(roll) (REP 103 signs).
void rotationMatrix(const Pose3D& p, double r[3][3]);

struct AgentTruth {
  Pose3D pose;
  double v = 0.0;         // m/s, forward speed
  double omega = 0.0;     // rad/s, yaw rate
  double distance = 0.0;  // m travelled so far
};

struct LaserScanOut {
  std::string agent;
  const LaserSpec* spec = nullptr;
  double stamp = 0.0;
  std::vector<float> ranges;  // m; +inf = no return (REP 117)
};

struct ImuOut {
  std::string agent;
  double stamp = 0.0;
  double roll = 0, pitch = 0,
         yaw = 0;               // rad, measured orientation (yaw from the magnetometer: biased in magnetic zones)
  double gyro[3] = {0, 0, 0};   // rad/s, body frame
  double accel[3] = {0, 0, 0};  // m/s^2, specific force in the body frame (gravity included)
  double magnetic_bias = 0.0;   // rad, the bias acting now (ground truth, for evaluation)
};

struct WheelOut {
  std::string agent;
  double stamp = 0.0;
  int32_t ticks[4] = {0, 0, 0, 0};    // LF, RF, LR, RR
  double velocity[4] = {0, 0, 0, 0};  // m/s measured over the last period
  double ticks_per_meter = 0.0;
  bool slipping = false;                // ground truth: the wheels' mean speed is off the body's by > slip_threshold
  double slip_ratio[4] = {0, 0, 0, 0};  // ground truth per wheel: (wheel speed - ground speed) / ground speed (+ spins)
};

struct LurkerStateOut {
  std::string agent;
  double stamp = 0.0;
  int8_t left_track = 0, right_track = 0;          // -1, 0, 1 as commanded to the relays
  double front_flipper = 0.0, rear_flipper = 0.0;  // rad
};

struct RfidOut {
  std::string agent;
  double stamp = 0.0;
  std::string uid;
  bool self_deployed = false;
};

struct TagDropOut {
  std::string agent;
  double stamp = 0.0;
  std::string uid;
  double x = 0, y = 0;
};

// Truth labels of rendered pixels (victim detection data sets).
enum PixelLabel : uint8_t { LABEL_BACKGROUND = 0, LABEL_HUMAN = 1, LABEL_FAKE = 2 };

struct ImageOut {
  std::string agent;
  std::string camera;  // "camera_color" (bgr8), "camera_thermal" (mono8, 0..255 = 10..50 deg C), "camera_side" (mono8)
  double stamp = 0.0;
  int width = 0, height = 0, channels = 0;
  std::vector<uint8_t> data;
};

struct RadioLinkOut {
  std::string a, b;       // agent names or "station"
  double signal_dbm = 0;  // received power
  double distance = 0;    // m
  int walls = 0;
  bool connected = false;
};

struct TruthOut {
  std::string agent;
  double stamp = 0.0;
  AgentTruth truth;
};

// Receives everything the simulator produces. Default implementations ignore the output.
class SimSink {
 public:
  virtual ~SimSink() = default;
  // A sink that drops images anyway says so, and the cameras are not rendered.
  virtual bool wantsImages() const { return true; }               // colour and thermal cameras
  virtual bool wantsSideImages() const { return wantsImages(); }  // the Lurker's side camera (visual odometry)
  virtual void clock(double /*stamp*/) {}
  virtual void laser(const LaserScanOut&) {}
  virtual void imu(const ImuOut&) {}
  virtual void wheels(const WheelOut&) {}
  virtual void lurker(const LurkerStateOut&) {}
  virtual void rfid(const RfidOut&) {}
  virtual void tagDropped(const TagDropOut&) {}
  virtual void image(const ImageOut&) {}
  virtual void radio(double /*stamp*/, const std::vector<RadioLinkOut>&) {}
  virtual void truth(const TruthOut&) {}
};

struct Tag {
  std::string uid;
  double x = 0, y = 0;
  std::string dropped_by;       // "" for pre-placed tags
  std::vector<uint8_t> memory;  // user memory, zero-initialised
};

// Distance (m) from each cell of the map to the nearest solid cell (0 inside solid cells), row-major.
std::vector<float> clearanceField(const OccupancyMap& map);

// 8-connected A* on the map inflated by a clearance (m), between two points; returns waypoints (string-pulled cell
// centres, then the goal itself). Empty if there is no path. The inflated grid is computed once per planner.
class PathPlanner {
 public:
  PathPlanner(const OccupancyMap& map, double clearance);
  std::vector<std::pair<double, double>> plan(double x0, double y0, double x1, double y1) const;
  double clearance() const { return clearance_; }

 private:
  const OccupancyMap& map_;
  double clearance_;
  std::vector<uint8_t> blocked_;
};

// One-off planning (builds a PathPlanner).
std::vector<std::pair<double, double>> planPath(const OccupancyMap& map, double clearance, double x0, double y0,
                                                double x1, double y1);

class Simulator {
 public:
  Simulator(const Scenario& scenario, const OccupancyMap& map);
  ~Simulator();

  // Advances one physics step (scenario.rates.step) and emits what falls due to the sink.
  void step(SimSink& sink);
  double time() const;     // s, absolute (scenario.start_time + elapsed)
  double elapsed() const;  // s since start
  bool finished() const { return elapsed() >= scenario_.duration - 1e-9; }

  const Scenario& scenario() const { return scenario_; }
  const OccupancyMap& map() const { return map_; }
  const HeightField& heights() const { return heights_; }
  const std::vector<Tag>& tags() const { return tags_; }
  size_t agentCount() const;
  const AgentSpec& agentSpec(size_t i) const;
  const AgentTruth& agentTruth(size_t i) const;
  int agentIndex(const std::string& name) const;  // -1 if unknown
  int tagsRemaining(size_t agent) const;

  // Commands. A velocity command overrides the route until it expires (s of sim time).
  void commandVelocity(size_t agent, double v, double omega, double duration = 0.5);
  // Lurker relays: tracks -1/0/1 per side (override the route until `duration` s pass), flippers -1 lower, 0 hold,
  // 1 raise (they keep moving until commanded 0 or at their limits).
  void commandLurker(size_t agent, int left_track, int right_track, int front_flipper, int rear_flipper,
                     double duration = 0.5);
  // Replaces the agent's route by a planned path to (x, y). Returns false if no path exists.
  bool commandGoal(size_t agent, double x, double y);

  struct DeployResult {
    bool success = false;
    std::string uid;
    int remaining = 0;
    std::string message;
  };
  DeployResult deployTag(size_t agent, SimSink* sink = nullptr);
  // Tag memory access, only for tags inside the agent's reader footprint. On failure, message says why.
  bool readTag(size_t agent, const std::string& uid, int offset, int length, std::vector<uint8_t>* out,
               std::string* message) const;
  bool writeTag(size_t agent, const std::string& uid, int offset, const std::vector<uint8_t>& data, int* written,
                std::string* message);
  // True if a tag lies inside the agent's RFID antenna footprint (robot 20 x 15 cm, human radius 30 cm).
  bool tagInReach(size_t agent, const Tag& tag) const;

  // Rendering of one agent's colour and thermal camera now (also used by the scheduled output).
  // labels (optional): per pixel LABEL_BACKGROUND, LABEL_HUMAN or LABEL_FAKE, the truth of victim detection.
  ImageOut renderColor(size_t agent, std::vector<uint8_t>* labels = nullptr) const;
  ImageOut renderThermal(size_t agent, std::vector<uint8_t>* labels = nullptr) const;
  ImageOut renderSide(size_t agent) const;  // "camera_side", mono8 (Lurker visual odometry)
  // One planar laser beam: the map's walls and the victims and fakes standing in the scan plane (discs of
  // kVictimScanRadius / fakeScanRadius; not in the map, so they block neither motion nor radio).
  double planarRange(double x, double y, double theta, double max_range) const;
  // One 3D laser beam (for tests and the tilted laser): range from the sensor pose along the beam, max if no hit.
  double castBeam3D(const Pose3D& sensor, double beam_angle, double pitch_down, double yaw, double max_range) const;

 private:
  std::vector<std::array<double, 3>> scan_discs_;  // x, y, radius (m) of what planarRange sees besides walls
  struct AgentState;
  // One physics step of an agent, in named parts: what it wants (a command or its route), how relays and inertia
  // let it move, whether clutter lets it, recovery when wedged, and what its wheels measure meanwhile.
  struct Motion {
    double v = 0.0, omega = 0.0;  // m/s, rad/s
    double heading_error = 0.0;   // rad to the next waypoint
    bool commanded = false;       // from an external velocity command, not the route
  };
  void moveAgent(AgentState& a, double dt);
  Motion desiredMotion(AgentState& a, double dt);
  void driveRelays(AgentState& a, Motion* m) const;
  void moveFlippers(AgentState& a, double dt) const;
  bool stepPosition(AgentState& a, double v, double dt) const;
  void recoverFromStuck(AgentState& a);
  void turnWheels(AgentState& a, double v, double omega, double dt);
  const PathPlanner& plannerFor(const AgentState& a) const;
  void emitLaser(AgentState& a, const LaserSpec& spec, SimSink& sink);
  void emitImu(AgentState& a, SimSink& sink);
  void emitWheels(AgentState& a, SimSink& sink);
  void emitRfid(AgentState& a, SimSink& sink);
  void emitRadio(SimSink& sink);
  bool due(double rate) const;
  Pose3D sensorPose(const AgentState& a, double x, double y, double z) const;
  void settleOnTerrain(AgentState& a) const;
  double clearance(double x, double y) const;  // m to the nearest obstacle

  Scenario scenario_;
  OccupancyMap map_;
  HeightField heights_;
  std::vector<Tag> tags_;
  std::vector<std::unique_ptr<AgentState>> agents_;
  std::vector<size_t> pending_drops_;
  std::map<double, std::unique_ptr<PathPlanner>> planners_;  // by planning clearance
  std::vector<float> clearance_;                             // agents whose releaser fires at the end of this step
  int64_t steps_ = 0;
};

}  // namespace rescue_sim
