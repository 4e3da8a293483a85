// Elevation mapping against the simulator's ground truth and against OctoMap, in one run (issue 6; thesis 5.3).
// The Lurker of a rescue_sim scenario drives its route over ramps, stairs and step fields; every 683-beam scan of its
// 35-degree tilted laser goes into rescue_mapping::ElevationMap at the pose of rescue_mapping::Pose3DTracker, which
// integrates the distance driven (truth, with a scale error) with the IMU's pitch (plus a constant bias) and yaw,
// and corrects its height with the map under the robot (thesis Fig. 5.4). Then:
//   accuracy: RMS height error over the cells of the height primitives against the true height field, and the
//             fraction of those cells whose error is inside 2 sigma (their inflated standard deviation);
//   speed:    the same scans at the same poses, timed: our per-scan update without and with incremental smoothing,
//             the 3D pose update, a full smoothing pass over a 300 x 300 map, and inserting the same end points
//             (with their sensor origin, ray casting) into an octomap::OcTree at the map's cell size.
//   elevation_bench --scenario S.yaml [--agent lurker1] [--pitch-bias-deg B] [--scale-error E] [--no-correction]
//                   [--bias-in-laser] [--planar-dead-reckoning] [--sigma-pitch-deg D] [--gate G]
//                   [--max-spread M] [--accuracy-cells N] [--png PREFIX] [--octomap-bt FILE]
// Last line: JSON.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <octomap/octomap.h>

#include "rescue_mapping/elevation_map.h"
#include "rescue_mapping/map_images.h"
#include "rescue_mapping/pose3d_tracker.h"
#include "rescue_sim/map.h"
#include "rescue_sim/scenario.h"
#include "rescue_sim/simulator.h"

namespace {

struct Scan {
  Eigen::Isometry3d sensor;  // estimated pose of the laser in the map
  double height_variance;
  std::vector<float> ranges;
  double angle_min, angle_increment, range_max;
  double delta, phi, theta;  // the 3D tracker's inputs at this scan
};

Eigen::Matrix3d bodyRotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX())).toRotationMatrix();
}

class Mapper : public rescue_sim::SimSink {
 public:
  Mapper(const rescue_sim::Simulator& sim, int agent, const rescue_mapping::ElevationMapOptions& mo,
         double pitch_bias, double scale_error, bool correct, bool bias_in_laser,
         const rescue_mapping::Pose3DTrackerOptions& to)
      : sim_(sim), agent_(agent), name_(sim.agentSpec(agent).name), map(mo, Eigen::Vector2d(0, 0)),
        tracker(to), pitch_bias_(pitch_bias), scale_error_(scale_error), correct_(correct), bias_in_laser_(bias_in_laser) {
    const auto& t = sim.agentTruth(agent).pose;
    tracker.reset(Eigen::Vector3d(t.x, t.y, t.z));
    map.recenter(t.x, t.y);
    last_distance_ = sim.agentTruth(agent).distance;
  }
  bool wantsImages() const override { return false; }
  void imu(const rescue_sim::ImuOut& o) override {
    if (o.agent != name_) return;
    imu_ = o;
    have_imu_ = true;
  }
  void laser(const rescue_sim::LaserScanOut& o) override {
    if (o.agent != name_ || o.spec->pitch == 0.0 || !have_imu_) return;
    const auto& truth = sim_.agentTruth(agent_);
    const double delta = (truth.distance - last_distance_) * (1.0 + scale_error_);
    last_distance_ = truth.distance;
    const double pitch = imu_.pitch + pitch_bias_;  // REP 103, nose down positive
    // The thesis's experiment biased the pitch the height is predicted from; --bias-in-laser also tilts the
    // laser's attitude by it (an IMU that gives both).
    const double laser_pitch = bias_in_laser_ ? pitch : imu_.pitch;
    const double phi = -pitch;                     // the tracker's: climbing positive
    const auto t0 = std::chrono::steady_clock::now();
    tracker.predict(delta, phi, imu_.yaw);
    // A localised robot (scan matching): the planar position is the truth's, the height the tracker's. With
    // --planar-dead-reckoning the tracker's own x, y (distance and IMU yaw) are used, and a position error shows
    // as a misplaced ramp.
    if (planar_truth_) tracker.setPlanarPosition(truth.pose.x, truth.pose.y);
    if (correct_) tracker.correctFromMap(map);
    pose_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++pose_updates;
    map.addMotion(delta, imu_.yaw - last_yaw_);
    last_yaw_ = imu_.yaw;
    Scan s;
    const Eigen::Vector3d q = tracker.position();
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = bodyRotation(imu_.roll, laser_pitch, imu_.yaw);
    base.translation() = q;
    Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
    mount.translation() = Eigen::Vector3d(o.spec->x, o.spec->y, o.spec->z);
    mount.linear() = Eigen::AngleAxisd(o.spec->pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
    s.sensor = base * mount;
    s.height_variance = tracker.covariance()(2, 2);
    s.ranges = o.ranges;
    s.angle_min = -0.5 * o.spec->fov;
    s.angle_increment = o.spec->fov / (o.spec->beams - 1);
    s.range_max = o.spec->range_max;
    s.delta = delta, s.phi = phi, s.theta = imu_.yaw;
    map.recenterIfNear(q.x(), q.y(), 0.3 * map.cells() * map.cellSize());
    map.insertScan(s.sensor, s.ranges, s.angle_min, s.angle_increment, s.height_variance);
    scans.push_back(std::move(s));
    if (std::getenv("ELEVATION_BENCH_TRACE") && scans.size() % 40 == 0)
      std::cerr << "trace t=" << o.stamp << " x=" << truth.pose.x << " y=" << truth.pose.y << " z=" << truth.pose.z
                << " est=" << q.z() << " pitch=" << imu_.pitch << " var=" << tracker.covariance()(2, 2) << "\n";
  }

  const rescue_sim::Simulator& sim_;
  int agent_;
  std::string name_;
  rescue_mapping::ElevationMap map;
  rescue_mapping::Pose3DTracker tracker;
  std::vector<Scan> scans;
  double pose_seconds = 0.0;
  long pose_updates = 0;

 private:
  double pitch_bias_, scale_error_;
  bool correct_, bias_in_laser_;

 public:
  bool planar_truth_ = true;

 private:
  rescue_sim::ImuOut imu_;
  bool have_imu_ = false;
  double last_distance_ = 0.0, last_yaw_ = 0.0;
};

// Ground truth exists for the floor only: a cell within `clear` of a wall holds the wall's top, not a ground height.
bool nearWall(const rescue_sim::OccupancyMap& occ, double x, double y, double clear) {
  for (double dy = -clear; dy <= clear + 1e-9; dy += clear)
    for (double dx = -clear; dx <= clear + 1e-9; dx += clear)
      if (occ.solid(x + dx, y + dy)) return true;
  return false;
}

bool onPrimitive(const rescue_sim::HeightField& hf, double x, double y, double margin) {
  for (const auto& p : hf.primitives())
    if (x > p.x0 + margin && x < p.x1 - margin && y > p.y0 + margin && y < p.y1 - margin) return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, agent_name = "lurker1", png, bt;
  double bias_deg = 0.0, scale_error = 0.0;
  bool correct = true, bias_in_laser = false;
  int accuracy_cells = 700;
  double sigma_pitch_deg = -1, gate = -1, spread = -1;  // < 0: the shipped Pose3DTrackerOptions
  bool planar_dr = false;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) { std::cerr << "elevation_bench: " << k << " needs a value\n"; std::exit(2); }
      return argv[++i];
    };
    if (k == "--scenario") scenario_path = next();
    else if (k == "--agent") agent_name = next();
    else if (k == "--pitch-bias-deg") bias_deg = std::stod(next());
    else if (k == "--scale-error") scale_error = std::stod(next());
    else if (k == "--no-correction") correct = false;
    else if (k == "--bias-in-laser") bias_in_laser = true;
    else if (k == "--sigma-pitch-deg") sigma_pitch_deg = std::stod(next());
    else if (k == "--max-spread") spread = std::stod(next());
    else if (k == "--planar-dead-reckoning") planar_dr = true;
    else if (k == "--gate") gate = std::stod(next());
    else if (k == "--png") png = next();
    else if (k == "--accuracy-cells") accuracy_cells = std::stoi(next());
    else if (k == "--octomap-bt") bt = next();
    else {
      std::cerr << "usage: elevation_bench --scenario S.yaml [--agent lurker1] [--pitch-bias-deg B] [--scale-error E]"
                   " [--no-correction] [--bias-in-laser] [--planar-dead-reckoning] [--sigma-pitch-deg D] [--gate G]"
                   " [--max-spread M] [--accuracy-cells N] [--png PREFIX] [--octomap-bt FILE]\n";
      return 2;
    }
  }
  if (scenario_path.empty()) { std::cerr << "elevation_bench: --scenario is required\n"; return 2; }
  rescue_sim::Scenario sc;
  try {
    sc = rescue_sim::loadScenario(scenario_path);
  } catch (const std::exception& e) {
    std::cerr << "elevation_bench: " << e.what() << "\n";
    return 1;
  }
  const rescue_sim::OccupancyMap occ = rescue_sim::OccupancyMap::loadYaml(sc.map_yaml);
  rescue_sim::Simulator sim(sc, occ);
  const int agent = sim.agentIndex(agent_name);
  if (agent < 0) { std::cerr << "elevation_bench: no agent " << agent_name << "\n"; return 1; }
  rescue_mapping::ElevationMapOptions mo;  // the shipped defaults: 300 cells of 5 cm (timing, as the thesis's)
  // For accuracy the map holds the whole route (the shipped map rolls and forgets what lies 7.5 m behind).
  rescue_mapping::ElevationMapOptions big = mo;
  big.cells = accuracy_cells;
  rescue_mapping::Pose3DTrackerOptions to;  // the shipped defaults
  if (sigma_pitch_deg > 0) to.sigma_pitch = sigma_pitch_deg * M_PI / 180.0;
  if (gate > 0) to.correction_gate = gate;
  if (spread > 0) to.ground_max_spread = spread;
  Mapper mapper(sim, agent, big, bias_deg * M_PI / 180.0, scale_error, correct, bias_in_laser, to);

  mapper.planar_truth_ = !planar_dr;
  while (!sim.finished()) sim.step(mapper);
  if (mapper.scans.empty()) { std::cerr << "elevation_bench: agent " << agent_name << " has no tilted laser\n"; return 1; }

  // Accuracy over the height primitives (5 cm inside their borders: a cell straddling an edge has no single height).
  const auto& map = mapper.map;
  double sum2 = 0.0;
  long n = 0, inside = 0;
  std::vector<double> errors;
  for (int j = 0; j < map.cells(); ++j)
    for (int i = 0; i < map.cells(); ++i) {
      const auto& c = map.cell(i, j);
      if (!c.known()) continue;
      const Eigen::Vector2d x = map.cellCenter(i, j);
      if (!onPrimitive(sim.heights(), x.x(), x.y(), 0.05) || nearWall(occ, x.x(), x.y(), 0.1)) continue;
      const double e = c.height - sim.heights().height(x.x(), x.y());
      errors.push_back(std::abs(e));
      sum2 += e * e;
      inside += std::abs(e) <= 2.0 * std::sqrt(map.inflatedVariance(i, j));
      ++n;
    }
  std::sort(errors.begin(), errors.end());
  auto pct = [&](double q) { return errors.empty() ? NAN : errors[static_cast<size_t>(q * (errors.size() - 1))]; };
  const auto& truth = sim.agentTruth(agent).pose;
  const double final_height_error = mapper.tracker.position().z() - truth.z;

  // Speed, same scans and poses, one after the other.
  using clk = std::chrono::steady_clock;
  auto ms = [](clk::time_point a, clk::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  const size_t ns = mapper.scans.size();
  double t_plain = 0, t_smooth = 0, t_octo = 0;
  {
    rescue_mapping::ElevationMap m(mo, mapper.scans.front().sensor.translation().head<2>());
    const auto a = clk::now();
    for (const auto& s : mapper.scans) {
      m.recenterIfNear(s.sensor.translation().x(), s.sensor.translation().y(), 0.3 * m.cells() * m.cellSize());
      m.insertScan(s.sensor, s.ranges, s.angle_min, s.angle_increment, s.height_variance);
    }
    t_plain = ms(a, clk::now()) / ns;
  }
  double full_smoothing_ms = 0;
  {
    rescue_mapping::ElevationMap m(mo, mapper.scans.front().sensor.translation().head<2>());
    const auto a = clk::now();
    for (const auto& s : mapper.scans) {
      m.recenterIfNear(s.sensor.translation().x(), s.sensor.translation().y(), 0.3 * m.cells() * m.cellSize());
      m.insertScan(s.sensor, s.ranges, s.angle_min, s.angle_increment, s.height_variance);
      m.updateSmoothing();
    }
    t_smooth = ms(a, clk::now()) / ns;
    const int reps = 5;
    const auto b = clk::now();
    for (int r = 0; r < reps; ++r) m.smoothAll();
    full_smoothing_ms = ms(b, clk::now()) / reps;
  }
  size_t octo_points = 0, octo_leaves = 0;
  {
    octomap::OcTree tree(mo.cell_size);
    const auto a = clk::now();
    for (const auto& s : mapper.scans) {
      octomap::Pointcloud cloud;
      const Eigen::Matrix3d r = s.sensor.linear();
      const Eigen::Vector3d p = s.sensor.translation();
      for (size_t k = 0; k < s.ranges.size(); ++k) {
        const double d = s.ranges[k];
        if (!(d >= mo.range_min && d < mo.range_max)) continue;  // the points the elevation map uses
        const double b = s.angle_min + k * s.angle_increment;
        const Eigen::Vector3d e = p + d * (r.col(0) * std::cos(b) + r.col(1) * std::sin(b));
        cloud.push_back(static_cast<float>(e.x()), static_cast<float>(e.y()), static_cast<float>(e.z()));
      }
      octo_points += cloud.size();
      tree.insertPointCloud(cloud, octomap::point3d(p.x(), p.y(), p.z()));
    }
    t_octo = ms(a, clk::now()) / ns;
    octo_leaves = tree.getNumLeafNodes();
    if (!bt.empty() && !tree.writeBinary(bt)) std::cerr << "elevation_bench: cannot write " << bt << "\n";
  }
  if (!png.empty()) {
    std::string err;
    rescue_mapping::ElevationMap m = mapper.map;
    m.smoothAll();
    bool ok = rescue_mapping::writePng(png + "_height.png", rescue_mapping::heightImage(m, false, -0.05, 0.40), &err) &&
              rescue_mapping::writePng(png + "_height_smoothed.png", rescue_mapping::heightImage(m, true, -0.05, 0.40), &err) &&
              rescue_mapping::writePng(png + "_sigma.png", rescue_mapping::sigmaImage(m, 0.10), &err);
    if (!ok) std::cerr << "elevation_bench: " << err << "\n";
  }
  std::cout << "{\"scenario\": \"" << sc.name << "\", \"agent\": \"" << agent_name << "\", \"scans\": " << ns
            << ", \"beams_per_scan\": " << mapper.scans.front().ranges.size() << ", \"pitch_bias_deg\": " << bias_deg
            << ", \"scale_error\": " << scale_error << ", \"height_correction\": " << (correct ? "true" : "false")
            << ", \"bias_in_laser\": " << (bias_in_laser ? "true" : "false")
            << ", \"cells_evaluated\": " << n << ", \"rms_m\": " << (n ? std::sqrt(sum2 / n) : NAN)
            << ", \"median_abs_m\": " << pct(0.5) << ", \"p90_abs_m\": " << pct(0.9)
            << ", \"within_2sigma\": " << (n ? static_cast<double>(inside) / n : NAN)
            << ", \"final_height_error_m\": " << final_height_error
            << ", \"ours_ms_per_scan\": " << t_plain << ", \"ours_smoothed_ms_per_scan\": " << t_smooth
            << ", \"octomap_ms_per_scan\": " << t_octo << ", \"octomap_points_per_scan\": " << double(octo_points) / ns
            << ", \"octomap_leaves\": " << octo_leaves
            << ", \"pose_ms_per_update\": " << 1e3 * mapper.pose_seconds / std::max(1L, mapper.pose_updates)
            << ", \"full_smoothing_ms\": " << full_smoothing_ms << ", \"map_cells\": " << mo.cells << "}" << std::endl;
  return 0;
}
