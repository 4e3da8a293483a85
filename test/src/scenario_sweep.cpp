// Every pose tracker on every scenario (issue 19, part 0): the simulator drives the scenario's team once, in process
// and as fast as it can, and its sensor streams go straight into the ROS-free estimator cores as the nodelets use
// them (the same options as the shipped config/*.yaml, which test_slam_node_options holds equal to the defaults):
//   Zerg:       WheelOdometry (slip classifier, IMU yaw) -> KalmanDeadReckoning                   "wheels"
//               the same increments -> ScanMatcher on the horizontal laser                          "scan_matcher"
//   responder:  PedestrianDeadReckoning (steps, IMU heading) -> KalmanDeadReckoning                 "pdr"
// each with the IMU heading through the HeadingFilter (gyro + compass, magnetic disturbances rejected; the
// nodelets' default) and, for comparison, with the IMU's raw compass yaw ("..._raw_yaw"). The Lurker's visual
// odometry needs rendered camera images and is measured by bench/visual_odometry instead.
// Errors against ground truth with the known start pose and no alignment, as the demo report computes them: position
// RMS (ATE), final error, yaw RMS, and the share of samples whose position error lies within twice the estimator's
// own standard deviation (sqrt(var x + var y)), and by the position's NEES (e^T P^-1 e): its mean and the share within
// the 2-sigma region (<= 6.18).
//   scenario_sweep --scenario A.yaml [--scenario B.yaml ...] --slip-model slip_tree.yaml [--seed S] [--tum DIR]
// --tum writes every track and the ground truth as TUM files (DIR/<scenario>_<agent>_<estimator>.tum) for evo.
// One JSON line per scenario; the last line sums up (worst case over scenarios of each estimator's ratio to the
// wheels / raw-yaw baselines).
#include <algorithm>
#include <cmath>
#include <deque>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "rescue_common/se2.h"
#include "rescue_sim/map.h"
#include "rescue_sim/scenario.h"
#include "rescue_sim/simulator.h"
#include "rescue_slam/dead_reckoning.h"
#include "rescue_slam/heading_filter.h"
#include "rescue_slam/pedestrian_dead_reckoning.h"
#include "rescue_slam/scan_matcher.h"
#include "rescue_slam/slip_classifier.h"
#include "rescue_slam/wheel_odometry.h"

namespace {

using rescue_slam::Pose2D;

// One estimate sample and the error statistics of a track.
struct Track {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> pose;
  std::vector<double> sigma;  // m, sqrt(var x + var y)
  std::vector<Eigen::Matrix2d> position_covariance;
  void add(double stamp, const Pose2D& p, const Eigen::Matrix3d& c) {
    t.push_back(stamp);
    pose.emplace_back(p.x, p.y, p.theta);
    sigma.push_back(std::sqrt(std::max(0.0, c(0, 0) + c(1, 1))));
    position_covariance.push_back(c.topLeftCorner<2, 2>());
  }
};

struct Truth {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> pose;
  double distance = 0.0;
  // Nearest truth sample (50 Hz) to t.
  const Eigen::Vector3d& at(double s) const {
    auto it = std::lower_bound(t.begin(), t.end(), s);
    size_t i = static_cast<size_t>(it - t.begin());
    if (i >= t.size()) i = t.size() - 1;
    if (i > 0 && std::abs(t[i - 1] - s) < std::abs(t[i] - s)) --i;
    return pose[i];
  }
};

struct Errors {
  double ate = 0, final_error = 0, yaw_rms_deg = 0, within_2sigma = 0;
  // NEES of the position (e^T P^-1 e, 2 dof): its mean (2 when the covariance is right) and the share of samples
  // within the 2-sigma region (NEES <= 6.18, the chi2(2) 95.45 % point).
  double nees_mean = 0, within_2sigma_nees = 0;
  size_t samples = 0;
};

Errors errors(const Track& tr, const Truth& truth) {
  Errors e;
  double s2 = 0, y2 = 0;
  size_t inside = 0, inside_nees = 0;
  double nees_sum = 0;
  for (size_t i = 0; i < tr.t.size(); ++i) {
    const Eigen::Vector3d& g = truth.at(tr.t[i]);
    const Eigen::Vector2d ep = tr.pose[i].head<2>() - g.head<2>();
    const double d = ep.norm();
    // A covariance that is (near) zero: the start pose, known exactly; a tiny floor keeps the NEES finite.
    const Eigen::Matrix2d pc = tr.position_covariance[i] + 1e-10 * Eigen::Matrix2d::Identity();
    const double nees = ep.dot(pc.ldlt().solve(ep));
    nees_sum += nees;
    inside_nees += nees <= 6.18;
    const double dy = rescue_common::wrapAngle(tr.pose[i].z() - g.z());
    s2 += d * d, y2 += dy * dy;
    inside += d <= 2.0 * std::max(tr.sigma[i], 1e-9);
    e.final_error = d;
  }
  e.samples = tr.t.size();
  if (e.samples) {
    e.ate = std::sqrt(s2 / e.samples);
    e.yaw_rms_deg = std::sqrt(y2 / e.samples) * 180.0 / M_PI;
    e.within_2sigma = static_cast<double>(inside) / e.samples;
    e.nees_mean = nees_sum / e.samples;
    e.within_2sigma_nees = static_cast<double>(inside_nees) / e.samples;
  }
  return e;
}

// The body's orientation from the simulated IMU's roll, pitch, yaw (ZYX).
Eigen::Quaterniond orientation(const rescue_sim::ImuOut& o) {
  return Eigen::AngleAxisd(o.yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(o.pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(o.roll, Eigen::Vector3d::UnitX());
}

// The IMU heading as a nodelet sees it: filtered (the default) or the raw compass yaw.
struct Heading {
  bool filtered;
  rescue_slam::HeadingFilter filter;
  double compass_sigma;  // rad, of the raw compass yaw
  Heading(bool f, const rescue_slam::HeadingFilterOptions& o)
      : filtered(f), filter(o), compass_sigma(o.compass_sigma) {}
  double yaw(const rescue_sim::ImuOut& o) {
    if (!filtered) return o.yaw;
    filter.update(o.stamp, rescue_slam::verticalRate(orientation(o), Eigen::Vector3d(o.gyro[0], o.gyro[1], o.gyro[2])),
                  o.yaw);
    return filter.initialized() ? filter.heading() : o.yaw;
  }
  // rad, the spread of the last yaw (as ImuHeading::sigma in the nodelets).
  double sigma() const { return filtered && filter.initialized() ? filter.headingSigma() : compass_sigma; }
};

// A Zerg: wheel odometry into a dead reckoner and, through the increments since each scan, into the scan matcher.
struct ZergPipeline {
  Heading heading;
  rescue_slam::WheelOdometry wheels;
  rescue_slam::KalmanDeadReckoning dead_reckoning;
  // The same increments with the IMU heading taken as absolute (its own variance, not a sum of increments'):
  // the covariance model a heading-aided tracker should have (bench/covariance_consistency compares the two).
  rescue_slam::KalmanDeadReckoning absolute_heading;
  rescue_slam::KalmanDeadReckoning since_scan;
  std::unique_ptr<rescue_slam::ScanMatcher> matcher;
  std::deque<rescue_sim::WheelOut> pending_wheels;     // waiting for the IMU to reach their stamp (as the nodelet does)
  std::deque<rescue_sim::LaserScanOut> pending_scans;  // waiting for the odometry to reach their stamp
  double odometry_until = -1e300;
  Track wheels_track, matcher_track, absolute_track;
  std::map<std::string, unsigned long> statuses;
  bool heading_aiding = true;  // the IMU heading aids the scan matcher (as the nodelet's default)
  unsigned long headings_used = 0, headings_rejected = 0;

  ZergPipeline(bool filtered, const Pose2D& start, std::shared_ptr<rescue_slam::SlipClassifier> slip,
               const rescue_slam::ScanMatcherOptions& mo, const rescue_slam::HeadingFilterOptions& ho)
      : heading(filtered, ho),
        dead_reckoning(start),
        absolute_heading(start),
        since_scan(Pose2D()),
        matcher(new rescue_slam::ScanMatcher(mo, start)) {
    if (slip) wheels.setSlipClassifier(slip);
  }
  void imu(const rescue_sim::ImuOut& o) {
    wheels.imuYaw(o.stamp, heading.yaw(o));
    drain();
  }
  void encoders(const rescue_sim::WheelOut& o) {
    pending_wheels.push_back(o);
    drain();
  }
  void scan(const rescue_sim::LaserScanOut& o) {
    pending_scans.push_back(o);
    drainScans();
  }
  void drain() {
    while (!pending_wheels.empty() && wheels.latestImuStamp() >= pending_wheels.front().stamp) {
      const rescue_sim::WheelOut& w = pending_wheels.front();
      rescue_slam::WheelIncrement inc;
      const std::array<int32_t, 4> ticks{w.ticks[0], w.ticks[1], w.ticks[2], w.ticks[3]};
      if (wheels.encoders(w.stamp, ticks, w.ticks_per_meter, &inc) == rescue_slam::WheelOdometry::Result::OK) {
        drainScans(w.stamp);  // scans up to this sample's start are matched first
        dead_reckoning.predict(inc.d, inc.alpha, inc.covariance);
        since_scan.predict(inc.d, inc.alpha, inc.covariance);
        wheels_track.add(w.stamp, dead_reckoning.pose(), dead_reckoning.covariance());
        double yaw = 0.0;
        if (inc.rotation_from_imu && wheels.yawAt(w.stamp, &yaw)) {
          const double sigma = heading.sigma();
          Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
          c(0, 0) = inc.covariance(0, 0);
          c(1, 1) = sigma * sigma;
          absolute_heading.predictAbsoluteHeading(inc.d, yaw, c);
        } else {
          absolute_heading.predict(inc.d, inc.alpha, inc.covariance);
        }
        absolute_track.add(w.stamp, absolute_heading.pose(), absolute_heading.covariance());
      }
      odometry_until = w.stamp;
      pending_wheels.pop_front();
      drainScans();
    }
  }
  // Scans whose stamp the odometry has reached (before: those not after `before`).
  void drainScans(double before = 1e300) {
    while (!pending_scans.empty() && pending_scans.front().stamp <= odometry_until &&
           pending_scans.front().stamp <= before) {
      const rescue_sim::LaserScanOut& s = pending_scans.front();
      rescue_slam::LaserScan2D scan;
      scan.angle_min = -0.5 * s.spec->fov;
      scan.angle_increment = s.spec->fov / (s.spec->beams - 1);
      scan.range_min = s.spec->range_min;
      scan.range_max = s.spec->range_max;
      scan.ranges = s.ranges;
      const Pose2D& p = since_scan.pose();
      rescue_slam::HeadingObservation h;
      const bool aid = heading_aiding && wheels.yawAt(s.stamp, &h.heading);
      if (aid) {
        const double sigma = heading.sigma();
        h.variance = sigma * sigma;
      }
      const rescue_slam::ScanMatchResult r =
          matcher->update(scan, Eigen::Vector3d(p.x, p.y, p.theta), since_scan.covariance(), aid ? &h : nullptr);
      headings_used += r.heading_used;
      headings_rejected += r.heading_rejected;
      since_scan.reset(Pose2D(), Eigen::Matrix3d::Zero());
      ++statuses[rescue_slam::toString(r.status)];
      matcher_track.add(s.stamp, r.pose, r.covariance);
      pending_scans.pop_front();
    }
  }
};

struct PdrPipeline {
  Heading heading;
  rescue_slam::PedestrianDeadReckoning pdr;
  rescue_slam::KalmanDeadReckoning dead_reckoning;
  Track track;
  PdrPipeline(bool filtered, const Pose2D& start, const rescue_slam::HeadingFilterOptions& ho,
              const rescue_slam::PdrOptions& po)
      : heading(filtered, ho), pdr(po), dead_reckoning(start) {}
  void imu(const rescue_sim::ImuOut& o) {
    const double yaw = heading.yaw(o);
    rescue_slam::PdrStep step;
    if (!pdr.add(o.stamp, o.accel[0], o.accel[1], o.accel[2], yaw, &step)) return;
    dead_reckoning.predictAbsoluteHeading(step.d, step.heading, step.covariance);
    track.add(step.stamp, dead_reckoning.pose(), dead_reckoning.covariance());
  }
};

struct Agent {
  rescue_sim::AgentSpec::Type type;
  Truth truth;
  std::vector<std::unique_ptr<ZergPipeline>> zerg;  // [filtered, raw]
  std::vector<std::unique_ptr<PdrPipeline>> pdr;    // [filtered, raw]
  double magnetic_s = 0.0;                          // s spent in a magnetic zone (truth)
  double last_imu = -1.0;
};

struct Feeder : rescue_sim::SimSink {
  std::map<std::string, Agent>* agents;
  bool wantsImages() const override { return false; }
  bool wantsSideImages() const override { return false; }
  void truth(const rescue_sim::TruthOut& o) override {
    Agent& a = agents->at(o.agent);
    a.truth.t.push_back(o.stamp);
    a.truth.pose.emplace_back(o.truth.pose.x, o.truth.pose.y, o.truth.pose.yaw);
    a.truth.distance = o.truth.distance;
  }
  void imu(const rescue_sim::ImuOut& o) override {
    Agent& a = agents->at(o.agent);
    if (a.last_imu >= 0 && o.magnetic_bias != 0.0) a.magnetic_s += o.stamp - a.last_imu;
    a.last_imu = o.stamp;
    for (auto& z : a.zerg) z->imu(o);
    for (auto& p : a.pdr) p->imu(o);
  }
  void wheels(const rescue_sim::WheelOut& o) override {
    for (auto& z : agents->at(o.agent).zerg) z->encoders(o);
  }
  void laser(const rescue_sim::LaserScanOut& o) override {
    if (o.spec->name != "scan" || o.spec->pitch != 0.0) return;  // the horizontal laser only
    for (auto& z : agents->at(o.agent).zerg) z->scan(o);
  }
};

void writeTum(const std::string& path, const std::vector<double>& t, const std::vector<Eigen::Vector3d>& pose) {
  std::ofstream f(path);
  f << std::setprecision(12);
  for (size_t i = 0; i < t.size(); ++i)
    f << t[i] << " " << pose[i].x() << " " << pose[i].y() << " 0 0 0 " << std::sin(0.5 * pose[i].z()) << " "
      << std::cos(0.5 * pose[i].z()) << "\n";
}

std::string json(const Errors& e, double distance) {
  std::ostringstream s;
  s << std::setprecision(4) << "{\"ate_m\": " << e.ate << ", \"final_m\": " << e.final_error
    << ", \"yaw_rms_deg\": " << e.yaw_rms_deg << ", \"within_2sigma\": " << e.within_2sigma
    << ", \"within_2sigma_nees\": " << e.within_2sigma_nees << ", \"nees_mean\": " << e.nees_mean
    << ", \"samples\": " << e.samples << ", \"distance_m\": " << distance << "}";
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> scenarios;
  std::string slip_model, tum_dir;
  long seed = -1;
  bool heading_aiding = true;
  rescue_slam::PdrOptions pdr_options;  // the shipped defaults (config/pdr.yaml); overridable to study calibration
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--scenario")
      scenarios.push_back(v);
    else if (k == "--slip-model")
      slip_model = v;
    else if (k == "--seed")
      seed = std::atol(v.c_str());
    else if (k == "--tum")
      tum_dir = v;
    else if (k == "--pdr-sigma-d2-per-m")
      pdr_options.sigma_d2_per_m = std::atof(v.c_str());
    else if (k == "--pdr-sigma-theta-deg")
      pdr_options.sigma_theta = std::atof(v.c_str()) * M_PI / 180.0;
    else if (k == "--heading-aiding")
      heading_aiding = v != "0" && v != "false";
    else {
      std::cerr << "usage: scenario_sweep --scenario FILE [--scenario ...] --slip-model FILE [--seed S] [--tum DIR]"
                   " [--heading-aiding 0|1] [--pdr-sigma-d2-per-m V] [--pdr-sigma-theta-deg D]\n";
      return 2;
    }
  }
  if (scenarios.empty() || slip_model.empty()) {
    std::cerr << "scenario_sweep: give at least one --scenario and the --slip-model\n";
    return 2;
  }
  std::shared_ptr<rescue_slam::DecisionTree> tree;
  try {
    tree = std::make_shared<rescue_slam::DecisionTree>(rescue_slam::DecisionTree::loadYaml(slip_model));
  } catch (const std::exception& e) {
    std::cerr << "scenario_sweep: " << e.what() << "\n";
    return 1;
  }
  // Worst ratios over every scenario and agent: scan matcher / wheels, filtered / raw heading.
  double worst_matcher_vs_wheels = 0.0, worst_filtered_vs_raw_pdr = 0.0, worst_filtered_vs_raw_wheels = 0.0;
  for (const std::string& path : scenarios) {
    rescue_sim::Scenario sc;
    try {
      sc = rescue_sim::loadScenario(path);
    } catch (const std::exception& e) {
      std::cerr << "scenario_sweep: " << e.what() << "\n";
      return 1;
    }
    if (seed >= 0) sc.seed = static_cast<uint64_t>(seed);
    const rescue_sim::OccupancyMap map = rescue_sim::OccupancyMap::loadYaml(sc.map_yaml);
    rescue_sim::Simulator sim(sc, map);
    std::map<std::string, Agent> agents;
    const rescue_slam::HeadingFilterOptions pedestrian_heading;
    rescue_slam::HeadingFilterOptions xsens_heading;
    xsens_heading.compass_sigma = 0.5 * M_PI / 180.0;  // as config/wheel_odometry.yaml
    for (size_t i = 0; i < sim.agentCount(); ++i) {
      const rescue_sim::AgentSpec& s = sim.agentSpec(i);
      Agent& a = agents[s.name];
      a.type = s.type;
      const Pose2D start{s.x, s.y, s.theta};
      if (s.type == rescue_sim::AgentSpec::ZERG) {
        rescue_slam::ScanMatcherOptions mo;
        for (const rescue_sim::LaserSpec& l : s.lasers)
          if (l.name == "scan") mo.laser_pose = Eigen::Vector3d(l.x, l.y, 0.0);
        for (bool filtered : {true, false}) {
          a.zerg.emplace_back(new ZergPipeline(filtered, start, std::make_shared<rescue_slam::SlipClassifier>(*tree),
                                               mo, xsens_heading));
          a.zerg.back()->heading_aiding = heading_aiding;
        }
      } else if (s.type == rescue_sim::AgentSpec::PEDESTRIAN) {
        for (bool filtered : {true, false})
          a.pdr.emplace_back(new PdrPipeline(filtered, start, pedestrian_heading, pdr_options));
      }
    }
    Feeder feeder;
    feeder.agents = &agents;
    while (!sim.finished()) sim.step(feeder);

    std::ostringstream out;
    out << "{\"scenario\": \"" << sc.name << "\", \"seed\": " << sc.seed << ", \"agents\": {";
    bool first = true;
    for (auto& kv : agents) {
      Agent& a = kv.second;
      if (a.zerg.empty() && a.pdr.empty()) continue;
      out << (first ? "" : ", ") << "\"" << kv.first << "\": {\"magnetic_zone_s\": " << a.magnetic_s;
      first = false;
      const double dist = a.truth.distance;
      if (!tum_dir.empty()) {
        const std::string base = tum_dir + "/" + sc.name + "_" + kv.first + "_";
        writeTum(base + "ground_truth.tum", a.truth.t, a.truth.pose);
        for (size_t k = 0; k < a.zerg.size(); ++k) {
          const std::string raw = k ? "_raw_yaw" : "";
          writeTum(base + "wheels" + raw + ".tum", a.zerg[k]->wheels_track.t, a.zerg[k]->wheels_track.pose);
          writeTum(base + "scan_matcher" + raw + ".tum", a.zerg[k]->matcher_track.t, a.zerg[k]->matcher_track.pose);
        }
        for (size_t k = 0; k < a.pdr.size(); ++k)
          writeTum(base + "pdr" + (k ? "_raw_yaw" : "") + ".tum", a.pdr[k]->track.t, a.pdr[k]->track.pose);
      }
      if (!a.zerg.empty()) {
        const Errors wf = errors(a.zerg[0]->wheels_track, a.truth), wr = errors(a.zerg[1]->wheels_track, a.truth);
        const Errors mf = errors(a.zerg[0]->matcher_track, a.truth), mr = errors(a.zerg[1]->matcher_track, a.truth);
        out << ", \"wheels\": " << json(wf, dist) << ", \"scan_matcher\": " << json(mf, dist)
            << ", \"wheels_absolute_heading\": " << json(errors(a.zerg[0]->absolute_track, a.truth), dist)
            << ", \"wheels_raw_yaw\": " << json(wr, dist) << ", \"scan_matcher_raw_yaw\": " << json(mr, dist)
            << ", \"scan_matcher_status\": {";
        bool f2 = true;
        for (const auto& st : a.zerg[0]->statuses) {
          out << (f2 ? "" : ", ") << "\"" << st.first << "\": " << st.second;
          f2 = false;
        }
        out << "}, \"scan_matcher_headings_used\": " << a.zerg[0]->headings_used
            << ", \"scan_matcher_headings_rejected\": " << a.zerg[0]->headings_rejected
            << ", \"magnetic_disturbances\": " << a.zerg[0]->heading.filter.disturbances();
        const bool moved = dist >= 1.0;  // agents without a route of their own (the demo's explorer drives them)
        if (moved && wf.ate > 0) worst_matcher_vs_wheels = std::max(worst_matcher_vs_wheels, mf.ate / wf.ate);
        if (moved && wr.ate > 0) worst_filtered_vs_raw_wheels = std::max(worst_filtered_vs_raw_wheels, wf.ate / wr.ate);
      }
      if (!a.pdr.empty()) {
        const Errors pf = errors(a.pdr[0]->track, a.truth), pr = errors(a.pdr[1]->track, a.truth);
        out << ", \"pdr\": " << json(pf, dist) << ", \"pdr_raw_yaw\": " << json(pr, dist)
            << ", \"magnetic_disturbances\": " << a.pdr[0]->heading.filter.disturbances();
        if (dist >= 1.0 && pr.ate > 0) worst_filtered_vs_raw_pdr = std::max(worst_filtered_vs_raw_pdr, pf.ate / pr.ate);
      }
      out << "}";
    }
    out << "}}";
    std::cout << out.str() << std::endl;
  }
  std::cout << std::setprecision(4) << "{\"scenarios\": " << scenarios.size()
            << ", \"worst_scan_matcher_over_wheels\": " << worst_matcher_vs_wheels
            << ", \"worst_wheels_filtered_over_raw_yaw\": " << worst_filtered_vs_raw_wheels
            << ", \"worst_pdr_filtered_over_raw_yaw\": " << worst_filtered_vs_raw_pdr << "}" << std::endl;
  return 0;
}
