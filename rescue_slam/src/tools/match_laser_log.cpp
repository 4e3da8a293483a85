// Runs the incremental scan matcher over a CARMEN laser log (FLASER lines) and writes the estimated trajectory,
// one line "t x y theta" (s, m, m, rad) per scan, for bench/relations and bench/corrected_log.
//   match_laser_log LOG [--out TRAJ.txt] [--fov RAD] [--max-range M] [--sigma-d M_PER_SQRT_M]
//                   [--sigma-theta RAD_PER_SQRT_RAD] [--sigma-theta-floor RAD] [--scans N] [--cell M]
//                   [--revisit-radius M] [--laser-x M] [--odometry-only] [--loop-closure]
//                   [--loop-min-score S] [--loop-radius M] [--loop-travel M] [--loop-final-chi2 C]
//                   [--loops-out LOOPS.txt]
// LOG is plain text ("-" reads stdin, so gzipped logs can be piped through zcat). Odometry is the FLASER line's
// odom_x odom_y odom_theta; its increments between scans get the stated noise model as covariance. Prints a JSON
// line with scans, seconds of computation, log duration and status counts. --loop-closure puts the matcher's poses
// (or, with --odometry-only, the odometry's) into LaserLoopCloser's keyframe graph and writes the trajectory it
// corrects, smoothed over the whole log; the JSON then has a "loop_closure" object (accepted, rejected, seconds).
// --loops-out writes the loop edges kept, "t_from t_to dx dy dtheta score sigma_xy ambiguity" per line (the stamps of
// the two scans).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "rescue_common/se2.h"
#include "rescue_slam/laser_loop_closure.h"
#include "rescue_slam/scan_matcher.h"

namespace {

struct LogScan {
  double t;
  Eigen::Vector3d odom;
  rescue_slam::LaserScan2D scan;
};

bool parseFlaser(const std::string& line, double fov, LogScan* out) {
  std::istringstream in(line);
  std::string tag;
  int n = 0;
  if (!(in >> tag >> n) || tag != "FLASER" || n <= 1) return false;
  out->scan.ranges.resize(n);
  for (int i = 0; i < n; ++i) {
    double r;
    if (!(in >> r)) return false;
    out->scan.ranges[i] = static_cast<float>(r);
  }
  double x, y, th, ox, oy, oth, t;
  if (!(in >> x >> y >> th >> ox >> oy >> oth >> t)) return false;
  out->t = t;
  out->odom = Eigen::Vector3d(ox, oy, oth);
  // CARMEN's 180-reading scans are 1-degree steps from -90 degrees; odd counts span the field of view exactly.
  const double inc = (n % 2 == 0) ? fov / n : fov / (n - 1);
  out->scan.angle_min = -fov / 2;
  out->scan.angle_increment = inc;
  out->scan.range_min = 0.01;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr
        << "usage: match_laser_log LOG|- [--out TRAJ.txt] [--fov RAD] [--max-range M] [--sigma-d S] [--sigma-theta S]\n"
           "       [--sigma-theta-floor S] [--scans N] [--cell M] [--odometry-only]\n";
    return 2;
  }
  std::string path = argv[1], out_path, loops_path;
  // Default odometry noise: what the MIT CSAIL log's wheel odometry needs (its heading errs by up to half a fast turn).
  double fov = M_PI, sensor_max = 81.0, sigma_d = 0.1, sigma_theta = 0.3, sigma_theta_floor = 0.002;
  bool odometry_only = false, loop_closure = false;
  rescue_slam::ScanMatcherOptions o;
  rescue_slam::LaserLoopClosureOptions lo;
  for (int i = 2; i < argc; ++i) {
    const std::string k = argv[i];
    auto next = [&]() -> double {
      if (i + 1 >= argc) {
        std::cerr << k << " needs a value\n";
        std::exit(2);
      }
      return std::atof(argv[++i]);
    };
    if (k == "--out")
      out_path = argv[++i];
    else if (k == "--fov")
      fov = next();
    else if (k == "--max-range")
      o.max_usable_range = next();
    else if (k == "--sensor-max")
      sensor_max = next();
    else if (k == "--sigma-d")
      sigma_d = next();
    else if (k == "--sigma-theta")
      sigma_theta = next();
    else if (k == "--sigma-theta-floor")
      sigma_theta_floor = next();
    else if (k == "--scans")
      o.local_map_scans = static_cast<int>(next());
    else if (k == "--cell")
      o.cell_size = next();
    else if (k == "--keyframe-distance")
      o.keyframe_distance = next();
    else if (k == "--revisit-radius")
      o.revisit_radius = next();
    else if (k == "--covariance-scale")
      o.match_covariance_scale = next();
    else if (k == "--laser-x")
      o.laser_pose.x() = next();
    else if (k == "--odometry-only")
      odometry_only = true;
    else if (k == "--loops-out")
      loops_path = i + 1 < argc ? argv[++i] : "";
    else if (k == "--loop-closure")
      loop_closure = true;
    else if (k == "--loop-min-score")
      lo.min_score = next();
    else if (k == "--loop-radius")
      lo.candidate_radius = next();
    else if (k == "--loop-travel")
      lo.min_loop_travel = next();
    else if (k == "--loop-window")
      lo.search_xy = next();
    else if (k == "--loop-final-chi2")
      lo.final_loop_chi2 = next();
    else if (k == "--loop-sigma-xy")
      lo.loop_sigma_xy = next();
    else if (k == "--loop-sigma-theta")
      lo.loop_sigma_theta = next();
    else if (k == "--loop-fine-cell")
      lo.fine_cell = next();
    else if (k == "--loop-fine-sigma")
      lo.fine_sigma = next();
    else if (k == "--loop-keyframe-distance")
      lo.keyframe_distance = next();
    else if (k == "--loop-submap")
      lo.submap_keyframes = static_cast<int>(next());
    else if (k == "--loop-max-chi2")
      lo.max_loop_chi2 = next();
    else if (k == "--loop-huber")
      lo.huber_width = next();
    else if (k == "--loop-max-ambiguity")
      lo.max_ambiguity = next();
    else if (k == "--loop-attempts")
      lo.max_attempts = static_cast<int>(next());
    else {
      std::cerr << "unknown option " << k << "\n";
      return 2;
    }
  }
  std::ifstream file;
  std::istream* in = &std::cin;
  if (path != "-") {
    file.open(path);
    if (!file) {
      std::cerr << "match_laser_log: cannot open " << path << "\n";
      return 1;
    }
    in = &file;
  }
  std::vector<LogScan> scans;
  std::string line;
  size_t malformed = 0;
  while (std::getline(*in, line)) {
    if (line.rfind("FLASER", 0) != 0) continue;
    LogScan s;
    if (parseFlaser(line, fov, &s)) {
      s.scan.range_max = sensor_max;
      scans.push_back(std::move(s));
    } else {
      ++malformed;
    }
  }
  if (scans.empty()) {
    std::cerr << "match_laser_log: no FLASER lines in " << path << "\n";
    return 1;
  }

  std::ofstream out;
  if (!out_path.empty()) out.open(out_path);
  std::ostream& traj = out_path.empty() ? std::cout : out;
  traj.setf(std::ios::fixed);
  traj.precision(6);

  lo.laser_pose = o.laser_pose;
  lo.max_usable_range = o.max_usable_range;
  rescue_slam::LaserLoopCloser closer(lo);
  std::vector<Eigen::Vector3d> poses;
  poses.reserve(scans.size());
  rescue_slam::ScanMatcher matcher(o, rescue_slam::Pose2D{scans[0].odom.x(), scans[0].odom.y(), scans[0].odom.z()});
  std::map<std::string, int> counts;
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t i = 0; i < scans.size(); ++i) {
    Eigen::Vector3d inc = Eigen::Vector3d::Zero();
    if (i > 0) inc = rescue_common::relativePose(scans[i - 1].odom, scans[i].odom);
    const double d = inc.head<2>().norm();
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    cov(0, 0) = cov(1, 1) = sigma_d * sigma_d * d + 1e-8;
    cov(2, 2) = sigma_theta * sigma_theta * std::abs(inc.z()) + sigma_theta_floor * sigma_theta_floor;
    Eigen::Vector3d pose;
    Eigen::Matrix3d increment_covariance = cov;
    if (odometry_only) {
      pose = scans[i].odom;
      ++counts["odometry"];
    } else {
      const auto r = matcher.update(scans[i].scan, inc, cov);
      ++counts[rescue_slam::toString(r.status)];
      pose = Eigen::Vector3d(r.pose.x, r.pose.y, r.pose.theta);
      if (i > 0) increment_covariance = r.increment_covariance;
    }
    if (loop_closure) closer.addScan("robot", scans[i].t, pose, increment_covariance, scans[i].scan);
    poses.push_back(pose);
  }
  if (loop_closure) closer.finish();  // the end of the log: the final consistency pass
  for (size_t i = 0; i < scans.size(); ++i) {
    const Eigen::Vector3d p = loop_closure ? closer.correct("robot", scans[i].t, poses[i]) : poses[i];
    traj << scans[i].t << " " << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  traj.flush();
  if (loop_closure && !loops_path.empty()) {
    std::ofstream loops(loops_path);
    loops.setf(std::ios::fixed);
    loops.precision(6);
    for (const auto& l : closer.loopEdges())
      loops << closer.keyframes()[l.from].stamp << " " << closer.keyframes()[l.to].stamp << " " << l.measurement.x()
            << " " << l.measurement.y() << " " << l.measurement.z() << " " << l.score << " " << l.sigma_xy << " "
            << l.ambiguity << "\n";
  }
  std::ostringstream js;
  js << "{\"scans\": " << scans.size() << ", \"malformed\": " << malformed << ", \"seconds\": " << secs
     << ", \"log_duration_s\": " << (scans.back().t - scans.front().t) << ", \"status\": {";
  bool first = true;
  for (const auto& kv : counts) {
    js << (first ? "" : ", ") << "\"" << kv.first << "\": " << kv.second;
    first = false;
  }
  js << "}";
  if (loop_closure) {
    const auto& st = closer.stats();
    js << ", \"loop_closure\": {\"keyframes\": " << st.keyframes
       << ", \"skipped_few_points\": " << st.skipped_few_points << ", \"candidates\": " << st.candidates
       << ", \"attempts\": " << st.attempts << ", \"accepted\": " << st.accepted
       << ", \"rejected_score\": " << st.rejected_score << ", \"rejected_consistency\": " << st.rejected_consistency
       << ", \"rejected_final\": " << st.rejected_final << ", \"kept\": " << closer.loopEdges().size()
       << ", \"optimisations\": " << st.optimisations << ", \"seconds_matching\": " << st.seconds_matching
       << ", \"seconds_optimising\": " << st.seconds_optimising << "}";
  }
  js << "}";
  std::cerr << js.str() << std::endl;
  return 0;
}
