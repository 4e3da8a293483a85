// Elevation mapping against the simulator's ground truth and against OctoMap, in one run (thesis 5.3), through the
// pipeline the nodelet runs (rescue_mapping::ElevationMapper): the Lurker of a rescue_sim scenario drives its route
// over ramps, stairs and step fields; its planar odometry (the truth's pose: a localised robot; with --scale-error a
// dead reckoning whose distance is off by that factor), the IMU's attitude (plus a constant pitch bias) and every
// 683-beam scan of its 35-degree tilted laser go into ElevationMapper, which places each scan at the 3D pose of its
// time and corrects its height with the map under the robot (thesis Fig. 5.4). Then:
//   accuracy: RMS height error over the cells of the height primitives against the true height field, and the
//             fraction of those cells inside 2 sigma: of the variance the cell got at its last update (the
//             measurement model's calibration) and of the variance inflated by the motion since (eq 5.15, what a
//             planner sees: conservative by design, since it covers the robot's drift relative to old cells);
//   speed:    the same inputs again, timed: the ElevationMapper per scan (3D pose, insertion) with the shipped
//             options (300 x 300 cells), the same plus incremental smoothing, a full smoothing pass, and inserting
//             the same end points (with their sensor origin, ray casting) into an octomap::OcTree at the cell size.
//   elevation_bench --scenario S.yaml [--agent lurker1] [--pitch-bias-deg B] [--scale-error E] [--no-correction]
//                   [--sigma-pitch-deg D] [--gate G] [--max-spread M] [--accuracy-cells N] [--png PREFIX]
//                   [--octomap-bt FILE]
// Last line: JSON.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <octomap/octomap.h>

#include "rescue_mapping/elevation_mapper.h"
#include "rescue_mapping/map_images.h"
#include "rescue_sim/map.h"
#include "rescue_sim/scenario.h"
#include "rescue_sim/simulator.h"

namespace {

// What the mapper was fed, in order, for the timing replay.
struct Input {
  enum Kind { ODOMETRY, ATTITUDE, SCAN } kind;
  double t;
  Eigen::Vector3d pose;        // ODOMETRY: x, y, yaw
  double roll = 0, pitch = 0;  // ATTITUDE
  size_t scan = 0;             // SCAN: index into the scans
};
struct Scan {
  Eigen::Isometry3d mount;
  std::vector<float> ranges;
  double angle_min, angle_increment, range_min, range_max;
};

class Feeder : public rescue_sim::SimSink {
 public:
  Feeder(const rescue_sim::Simulator& sim, int agent, rescue_mapping::ElevationMapper* mapper, double pitch_bias,
         double scale_error)
      : sim_(sim),
        agent_(agent),
        name_(sim.agentSpec(agent).name),
        mapper_(mapper),
        pitch_bias_(pitch_bias),
        scale_error_(scale_error) {
    const auto& p = sim.agentTruth(agent).pose;
    dead_reckoned_ = Eigen::Vector3d(p.x, p.y, p.yaw);
    last_truth_ = dead_reckoned_;
  }
  bool wantsImages() const override { return false; }
  void truth(const rescue_sim::TruthOut& o) override {
    if (o.agent != name_) return;
    const Eigen::Vector3d t(o.truth.pose.x, o.truth.pose.y, o.truth.pose.yaw);
    Eigen::Vector3d pose = t;
    if (scale_error_ != 0.0) {
      // Dead reckoning: the truth's step, its length off by the scale error, along the truth's heading.
      const double d = (t.head<2>() - last_truth_.head<2>()).norm() * (1.0 + scale_error_);
      dead_reckoned_ += Eigen::Vector3d(d * std::cos(t.z()), d * std::sin(t.z()), 0.0);
      dead_reckoned_.z() = t.z();
      pose = dead_reckoned_;
    }
    last_truth_ = t;
    feed(Input{Input::ODOMETRY, o.stamp, pose});
  }
  void imu(const rescue_sim::ImuOut& o) override {
    if (o.agent != name_) return;
    Input in{Input::ATTITUDE, o.stamp, Eigen::Vector3d::Zero()};
    in.roll = o.roll;
    in.pitch = o.pitch + pitch_bias_;  // REP 103, nose down positive
    feed(in);
  }
  void laser(const rescue_sim::LaserScanOut& o) override {
    if (o.agent != name_ || o.spec->pitch == 0.0) return;
    Scan s;
    s.mount.setIdentity();
    s.mount.translation() = Eigen::Vector3d(o.spec->x, o.spec->y, o.spec->z);
    s.mount.linear() = Eigen::AngleAxisd(o.spec->pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
    s.ranges = o.ranges;
    s.angle_min = -0.5 * o.spec->fov;
    s.angle_increment = o.spec->fov / (o.spec->beams - 1);
    s.range_min = o.spec->range_min;
    s.range_max = o.spec->range_max;
    scans.push_back(std::move(s));
    Input in{Input::SCAN, o.stamp, Eigen::Vector3d::Zero()};
    in.scan = scans.size() - 1;
    feed(in);
  }

  std::vector<Input> inputs;
  std::vector<Scan> scans;

 private:
  void feed(const Input& in) {
    inputs.push_back(in);
    apply(*mapper_, in, scans);
  }

 public:
  static void apply(rescue_mapping::ElevationMapper& m, const Input& in, const std::vector<Scan>& scans) {
    switch (in.kind) {
      case Input::ODOMETRY: m.addOdometry(in.t, in.pose); break;
      case Input::ATTITUDE: m.addAttitude(in.t, in.roll, in.pitch); break;
      case Input::SCAN: {
        const Scan& s = scans[in.scan];
        m.addScan(in.t, s.mount, s.ranges, s.angle_min, s.angle_increment, s.range_min, s.range_max);
        break;
      }
    }
  }

 private:
  const rescue_sim::Simulator& sim_;
  int agent_;
  std::string name_;
  rescue_mapping::ElevationMapper* mapper_;
  double pitch_bias_, scale_error_;
  Eigen::Vector3d dead_reckoned_, last_truth_;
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
  bool correct = true;
  int accuracy_cells = 700;
  double sigma_pitch_deg = -1, gate = -1, spread = -1;  // < 0: the shipped options
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "elevation_bench: " << k << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (k == "--scenario")
      scenario_path = next();
    else if (k == "--agent")
      agent_name = next();
    else if (k == "--pitch-bias-deg")
      bias_deg = std::stod(next());
    else if (k == "--scale-error")
      scale_error = std::stod(next());
    else if (k == "--no-correction")
      correct = false;
    else if (k == "--sigma-pitch-deg")
      sigma_pitch_deg = std::stod(next());
    else if (k == "--max-spread")
      spread = std::stod(next());
    else if (k == "--gate")
      gate = std::stod(next());
    else if (k == "--png")
      png = next();
    else if (k == "--accuracy-cells")
      accuracy_cells = std::stoi(next());
    else if (k == "--octomap-bt")
      bt = next();
    else {
      std::cerr << "usage: elevation_bench --scenario S.yaml [--agent lurker1] [--pitch-bias-deg B] [--scale-error E]"
                   " [--no-correction] [--sigma-pitch-deg D] [--gate G] [--max-spread M] [--accuracy-cells N]"
                   " [--png PREFIX] [--octomap-bt FILE]\n";
      return 2;
    }
  }
  if (scenario_path.empty()) {
    std::cerr << "elevation_bench: --scenario is required\n";
    return 2;
  }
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
  if (agent < 0) {
    std::cerr << "elevation_bench: no agent " << agent_name << "\n";
    return 1;
  }
  rescue_mapping::ElevationMapperOptions shipped;  // the nodelet's defaults: 300 cells of 5 cm (the thesis's N)
  if (sigma_pitch_deg > 0) shipped.tracker.sigma_pitch = sigma_pitch_deg * M_PI / 180.0;
  if (gate > 0) shipped.tracker.correction_gate = gate;
  if (spread > 0) shipped.tracker.ground_max_spread = spread;
  shipped.height_correction = correct;
  // For accuracy the map holds the whole route (the shipped map rolls and forgets what lies 7.5 m behind).
  rescue_mapping::ElevationMapperOptions big = shipped;
  big.map.cells = accuracy_cells;
  big.recenter_margin = 0.3 * big.map.cells * big.map.cell_size;
  rescue_mapping::ElevationMapper mapper(big);
  Feeder feeder(sim, agent, &mapper, bias_deg * M_PI / 180.0, scale_error);
  while (!sim.finished()) sim.step(feeder);
  if (feeder.scans.empty() || !mapper.started()) {
    std::cerr << "elevation_bench: agent " << agent_name << " has no tilted laser\n";
    return 1;
  }

  // Accuracy over the height primitives (5 cm inside their borders: a cell straddling an edge has no single height).
  const auto& map = mapper.map();
  double sum2 = 0.0;
  long n = 0, inside_update = 0, inside_inflated = 0, inside_mean = 0;
  double bias = 0.0, sum2_mean = 0.0;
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
      inside_update += std::abs(e) <= 2.0 * std::sqrt(c.variance);
      inside_inflated += std::abs(e) <= 2.0 * std::sqrt(map.inflatedVariance(i, j));
      const double em = c.mean_height - sim.heights().height(x.x(), x.y());
      inside_mean += std::abs(em) <= 2.0 * std::sqrt(c.mean_variance);
      sum2_mean += em * em;
      bias += e;
      ++n;
    }
  std::sort(errors.begin(), errors.end());
  auto pct = [&](double q) { return errors.empty() ? NAN : errors[static_cast<size_t>(q * (errors.size() - 1))]; };
  const double final_height_error = mapper.tracker().position().z() - sim.agentTruth(agent).pose.z;

  // Speed: the same inputs through the shipped pipeline, timed per scan.
  using clk = std::chrono::steady_clock;
  auto ms = [](clk::time_point a, clk::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  const size_t ns = feeder.scans.size();
  double t_plain = 0, t_smooth = 0, t_octo = 0, full_smoothing_ms = 0;
  {
    rescue_mapping::ElevationMapper m(shipped);
    const auto a = clk::now();
    for (const Input& in : feeder.inputs) Feeder::apply(m, in, feeder.scans);
    t_plain = ms(a, clk::now()) / ns;
  }
  {
    rescue_mapping::ElevationMapper m(shipped);
    const auto a = clk::now();
    for (const Input& in : feeder.inputs) {
      Feeder::apply(m, in, feeder.scans);
      if (in.kind == Input::SCAN && m.started()) m.map().updateSmoothing();
    }
    t_smooth = ms(a, clk::now()) / ns;
    const int reps = 5;
    const auto b = clk::now();
    for (int r = 0; r < reps; ++r) m.map().smoothAll();
    full_smoothing_ms = ms(b, clk::now()) / reps;
  }
  // OctoMap: the end points of the scans at the poses the mapper gave them (replayed once more, untimed).
  size_t octo_points = 0, octo_leaves = 0;
  {
    rescue_mapping::ElevationMapper m(shipped);
    std::map<double, size_t> scan_at;  // stamp -> scan (stamps are unique)
    for (const Input& in : feeder.inputs)
      if (in.kind == Input::SCAN) scan_at[in.t] = in.scan;
    std::vector<std::pair<Eigen::Isometry3d, size_t>> placed;
    for (const Input& in : feeder.inputs) {
      Feeder::apply(m, in, feeder.scans);
      for (const auto& p : m.takeProcessed())
        if (p.result == rescue_mapping::ElevationMapper::ScanResult::INSERTED)
          placed.emplace_back(p.base, scan_at.at(p.t));
    }
    octomap::OcTree tree(shipped.map.cell_size);
    const auto a = clk::now();
    for (const auto& pl : placed) {
      const Scan& s = feeder.scans[pl.second];
      const Eigen::Isometry3d sensor = pl.first * s.mount;
      octomap::Pointcloud cloud;
      const Eigen::Matrix3d r = sensor.linear();
      const Eigen::Vector3d p = sensor.translation();
      for (size_t j = 0; j < s.ranges.size(); ++j) {
        const double d = s.ranges[j];
        if (!(d >= shipped.map.range_min && d < shipped.map.range_max)) continue;  // the points the elevation map uses
        const double b = s.angle_min + j * s.angle_increment;
        const Eigen::Vector3d e = p + d * (r.col(0) * std::cos(b) + r.col(1) * std::sin(b));
        cloud.push_back(static_cast<float>(e.x()), static_cast<float>(e.y()), static_cast<float>(e.z()));
      }
      octo_points += cloud.size();
      tree.insertPointCloud(cloud, octomap::point3d(p.x(), p.y(), p.z()));
    }
    t_octo = placed.empty() ? NAN : ms(a, clk::now()) / placed.size();
    octo_leaves = tree.getNumLeafNodes();
    if (!bt.empty() && !tree.writeBinary(bt)) std::cerr << "elevation_bench: cannot write " << bt << "\n";
  }
  if (!png.empty()) {
    std::string err;
    rescue_mapping::ElevationMap m = map;
    m.smoothAll();
    bool ok = rescue_mapping::writePng(png + "_height.png", rescue_mapping::heightImage(m, false, -0.05, 0.40), &err) &&
              rescue_mapping::writePng(png + "_height_smoothed.png", rescue_mapping::heightImage(m, true, -0.05, 0.40),
                                       &err) &&
              rescue_mapping::writePng(png + "_sigma.png", rescue_mapping::sigmaImage(m, 0.10), &err);
    if (!ok) std::cerr << "elevation_bench: " << err << "\n";
  }
  std::cout << "{\"scenario\": \"" << sc.name << "\", \"agent\": \"" << agent_name << "\", \"scans\": " << ns
            << ", \"scans_inserted\": " << mapper.stats().scans
            << ", \"beams_per_scan\": " << feeder.scans.front().ranges.size() << ", \"pitch_bias_deg\": " << bias_deg
            << ", \"scale_error\": " << scale_error << ", \"height_correction\": " << (correct ? "true" : "false")
            << ", \"cells_evaluated\": " << n << ", \"rms_m\": " << (n ? std::sqrt(sum2 / n) : NAN)
            << ", \"median_abs_m\": " << pct(0.5) << ", \"p90_abs_m\": " << pct(0.9)
            << ", \"bias_m\": " << (n ? bias / n : NAN)
            << ", \"mean_surface_rms_m\": " << (n ? std::sqrt(sum2_mean / n) : NAN)
            << ", \"within_2sigma_mean_surface\": " << (n ? static_cast<double>(inside_mean) / n : NAN)
            << ", \"within_2sigma_at_update\": " << (n ? static_cast<double>(inside_update) / n : NAN)
            << ", \"within_2sigma_inflated\": " << (n ? static_cast<double>(inside_inflated) / n : NAN)
            << ", \"final_height_error_m\": " << final_height_error << ", \"ours_ms_per_scan\": " << t_plain
            << ", \"ours_smoothed_ms_per_scan\": " << t_smooth << ", \"octomap_ms_per_scan\": " << t_octo
            << ", \"octomap_points_per_scan\": " << double(octo_points) / ns << ", \"octomap_leaves\": " << octo_leaves
            << ", \"full_smoothing_ms\": " << full_smoothing_ms << ", \"map_cells\": " << shipped.map.cells << "}"
            << std::endl;
  return 0;
}
