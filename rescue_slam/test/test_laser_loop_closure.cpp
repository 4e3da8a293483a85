// LaserLoopCloser on scans ray-cast in a synthetic building (a corridor loop around a block, with pillars and door
// recesses so that places differ): drifting odometry around the loop, then the loop's closure; bad scans; two robots
// whose clocks differ; a false loop edge forced in.
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "rescue_common/se2.h"
#include "rescue_slam/laser_loop_closure.h"

namespace rescue_slam {
namespace {

using rescue_common::composePose;
using rescue_common::relativePose;

struct Segment {
  Eigen::Vector2d a, b;
};

std::vector<Segment> building() {
  std::vector<Segment> w;
  auto box = [&](double x0, double y0, double x1, double y1) {
    w.push_back({{x0, y0}, {x1, y0}});
    w.push_back({{x1, y0}, {x1, y1}});
    w.push_back({{x1, y1}, {x0, y1}});
    w.push_back({{x0, y1}, {x0, y0}});
  };
  box(0, 0, 20, 12);    // outer walls
  box(4, 4, 16, 8);     // the block the corridor runs around
  box(7, 0, 7.6, 1.2);  // pillars and recesses along the corridor, each place its own
  box(12, 0, 12.4, 0.6);
  box(19, 5, 20, 5.5);
  box(19.3, 9, 20, 10.5);
  box(9, 11, 10.5, 12);
  box(3.2, 11.4, 3.6, 12);
  box(0, 6.5, 0.8, 7.0);
  box(0, 2, 0.4, 3.5);
  box(10, 3.4, 11, 4);  // on the block's walls
  box(16, 6, 16.5, 6.4);
  box(6, 8, 6.3, 8.8);
  box(4, 5, 3.5, 5.6);
  return w;
}

LaserScan2D castScan(const std::vector<Segment>& walls, const Eigen::Vector3d& pose, std::mt19937* rng) {
  LaserScan2D s;
  s.angle_min = -M_PI / 2;
  s.angle_increment = M_PI / 180.0;
  s.range_min = 0.05;
  s.range_max = 20.0;
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int i = 0; i <= 180; ++i) {
    const double a = pose.z() + s.angle_min + i * s.angle_increment;
    const Eigen::Vector2d o = pose.head<2>(), d(std::cos(a), std::sin(a));
    double best = s.range_max;
    for (const auto& w : walls) {
      const Eigen::Vector2d e = w.b - w.a;
      const double den = d.x() * e.y() - d.y() * e.x();
      if (std::abs(den) < 1e-12) continue;
      const Eigen::Vector2d q = w.a - o;
      const double t = (q.x() * e.y() - q.y() * e.x()) / den;
      const double u = (q.x() * d.y() - q.y() * d.x()) / den;
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    s.ranges.push_back(static_cast<float>(best < s.range_max ? best + noise(*rng) : s.range_max));
  }
  return s;
}

// Waypoints of the corridor loop (the corridor's centre line, 2 m from the walls), driven `laps` times from (2, 2).
std::vector<Eigen::Vector3d> loopPath(double laps, double step = 0.1) {
  const std::vector<Eigen::Vector2d> corners = {{2, 2}, {18, 2}, {18, 10}, {2, 10}};
  std::vector<Eigen::Vector3d> out;
  const int legs = static_cast<int>(std::round(4 * laps));
  for (int l = 0; l < legs; ++l) {
    const Eigen::Vector2d a = corners[l % 4], b = corners[(l + 1) % 4];
    const double heading = std::atan2(b.y() - a.y(), b.x() - a.x());
    if (!out.empty()) {  // turn in place at the corner, 10 degrees a scan
      const double from = out.back().z();
      const double turn = rescue_common::wrapAngle(heading - from);
      for (int k = 1; k <= 9; ++k) out.emplace_back(a.x(), a.y(), rescue_common::wrapAngle(from + turn * k / 9.0));
    }
    const int n = static_cast<int>(std::round((b - a).norm() / step));
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
      out.emplace_back(p.x(), p.y(), heading);
    }
  }
  return out;
}

// Odometry with a systematic heading drift (deg per m) and scale error, as a poorly calibrated wheel odometry.
std::vector<Eigen::Vector3d> driftingOdometry(const std::vector<Eigen::Vector3d>& truth, double drift_deg_per_m,
                                              double scale, const Eigen::Vector3d& start) {
  std::vector<Eigen::Vector3d> odo = {start};
  for (size_t i = 1; i < truth.size(); ++i) {
    Eigen::Vector3d inc = relativePose(truth[i - 1], truth[i]);
    const double d = inc.head<2>().norm();
    inc.head<2>() *= scale;
    inc.z() += drift_deg_per_m * M_PI / 180.0 * d;
    odo.push_back(composePose(odo.back(), inc));
  }
  return odo;
}

Eigen::Matrix3d odometryCovariance(const Eigen::Vector3d& inc) {
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  const double d = inc.head<2>().norm();
  c(0, 0) = c(1, 1) = 0.03 * 0.03 * d + 1e-6;
  c(2, 2) = 0.02 * 0.02 * d + 0.05 * 0.05 * std::abs(inc.z()) + 1e-6;
  return c;
}

void feed(LaserLoopCloser* closer, const std::string& agent, double t0, const std::vector<Eigen::Vector3d>& truth,
          const std::vector<Eigen::Vector3d>& odo, std::mt19937* rng) {
  const auto walls = building();
  for (size_t i = 0; i < truth.size(); ++i) {
    const Eigen::Matrix3d cov = i == 0 ? Eigen::Matrix3d::Zero() : odometryCovariance(relativePose(odo[i - 1], odo[i]));
    closer->addScan(agent, t0 + 0.1 * i, odo[i], cov, castScan(walls, truth[i], rng));
  }
}

// Largest position error of the corrected poses against truth, and the kept loop edges' worst error against truth.
struct Errors {
  double max_position = 0.0, final_position = 0.0;
  double worst_loop_position = 0.0, worst_loop_heading = 0.0;
};

Errors errors(const LaserLoopCloser& c, const std::vector<std::vector<Eigen::Vector3d>>& truths,
              const std::vector<std::string>& agents) {
  Errors out;
  std::vector<Eigen::Vector3d> true_pose(c.keyframes().size());
  for (size_t k = 0; k < c.keyframes().size(); ++k) {
    const LaserKeyframe& kf = c.keyframes()[k];
    size_t a = 0;
    while (agents[a] != kf.agent) ++a;
    // Stamps are t0 + 0.1 i: the scan index from the stamp's tenths (t0 is a whole second).
    const double t0 = std::floor(kf.stamp / 1000.0) * 1000.0;
    const size_t i = static_cast<size_t>(std::lround((kf.stamp - t0) * 10.0));
    true_pose[k] = truths[a][i];
    const double e = (kf.pose.head<2>() - truths[a][i].head<2>()).norm();
    out.max_position = std::max(out.max_position, e);
    out.final_position = e;
  }
  for (const auto& l : c.loopEdges()) {
    const Eigen::Vector3d truth = relativePose(true_pose[l.from], true_pose[l.to]);
    const Eigen::Vector3d err = relativePose(truth, l.measurement);
    out.worst_loop_position = std::max(out.worst_loop_position, err.head<2>().norm());
    out.worst_loop_heading = std::max(out.worst_loop_heading, std::abs(err.z()));
  }
  return out;
}

TEST(LaserLoopClosure, ClosesTheCorridorLoopAndRemovesTheDrift) {
  std::mt19937 rng(7);
  const auto truth = loopPath(1.25);
  const auto odo = driftingOdometry(truth, 0.1, 1.01, truth.front());
  // Without loop closure: the odometry's own error at the end, around one lap and a quarter (hand-checked: a 2.5 deg
  // heading error after one lap's 48 m and 1 % of scale give about a metre).
  const double odometry_final = (odo.back().head<2>() - truth.back().head<2>()).norm();
  EXPECT_GT(odometry_final, 0.6);

  LaserLoopCloser closer;
  feed(&closer, "zerg1", 0.0, truth, odo, &rng);
  closer.optimize();
  const auto& st = closer.stats();
  EXPECT_GT(st.keyframes, 100);
  EXPECT_GE(static_cast<int>(closer.loopEdges().size()), 3) << "accepted " << st.accepted;
  const Errors e = errors(closer, {truth}, {"zerg1"});
  std::printf(
      "odometry final %.3f m; corrected final %.3f max %.3f; loops kept %zu of %d (%d attempts), worst loop "
      "%.3f m %.2f deg\n",
      odometry_final, e.final_position, e.max_position, closer.loopEdges().size(), st.accepted, st.attempts,
      e.worst_loop_position, e.worst_loop_heading * 180 / M_PI);
  EXPECT_LT(e.final_position, 0.25) << "odometry alone " << odometry_final;
  EXPECT_LT(e.final_position, 0.4 * odometry_final);
  // No false loop edge kept: each agrees with the true relative pose.
  EXPECT_LT(e.worst_loop_position, 0.3);
  EXPECT_LT(e.worst_loop_heading, 5.0 * M_PI / 180.0);
  // Corrected poses between keyframes follow their keyframe.
  const Eigen::Vector3d corrected = closer.correct("zerg1", 0.1 * (truth.size() - 1), odo.back());
  EXPECT_LT((corrected.head<2>() - truth.back().head<2>()).norm(), 0.3);
}

TEST(LaserLoopClosure, BadScansAreSkippedAndCounted) {
  std::mt19937 rng(3);
  LaserLoopCloser closer;
  const auto walls = building();
  const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 1e-4;
  LaserScan2D good = castScan(walls, Eigen::Vector3d(2, 2, 0), &rng);
  EXPECT_EQ(closer.addScan("a", 0.0, Eigen::Vector3d(2, 2, 0), cov, good), 0);
  LaserScan2D nan = good, inf = good, far = good, few = good;
  for (auto& r : nan.ranges) r = std::numeric_limits<float>::quiet_NaN();
  for (auto& r : inf.ranges) r = std::numeric_limits<float>::infinity();
  for (auto& r : far.ranges) r = far.range_max;
  for (size_t i = 10; i < few.ranges.size(); ++i) few.ranges[i] = few.range_max;  // 10 points left
  int t = 1;
  for (const LaserScan2D* s : {&nan, &inf, &far, &few})
    EXPECT_EQ(closer.addScan("a", t, Eigen::Vector3d(2 + 0.6 * t, 2, 0), cov, *s), -1), ++t;
  EXPECT_EQ(closer.stats().skipped_few_points, 4);
  EXPECT_EQ(closer.addScan("a", 5.0, Eigen::Vector3d(2, std::nan(""), 0), cov, good), -1);
  EXPECT_EQ(closer.stats().skipped_bad_pose, 1);
  // A good scan afterwards is a keyframe again, linked to the first across the skipped ones.
  EXPECT_EQ(closer.addScan("a", 6.0, Eigen::Vector3d(5, 2, 0), cov, castScan(walls, Eigen::Vector3d(5, 2, 0), &rng)),
            1);
  EXPECT_EQ(closer.stats().keyframes, 2);
  for (const auto& k : closer.keyframes()) EXPECT_TRUE(k.pose.allFinite());
}

TEST(LaserLoopClosure, RobotsWhoseClocksDifferCloseLoopsWithEachOther) {
  std::mt19937 rng(11);
  // Robot a drives the first two legs; robot b (its clock 1000 s ahead) drives them later with worse odometry.
  auto truth = loopPath(0.5);
  const auto odo_a = driftingOdometry(truth, 0.0, 1.0, truth.front());
  const auto odo_b = driftingOdometry(truth, 0.12, 1.02, truth.front());
  LaserLoopClosureOptions o;
  LaserLoopCloser closer(o);
  feed(&closer, "a", 0.0, truth, odo_a, &rng);
  feed(&closer, "b", 1000.0, truth, odo_b, &rng);
  closer.optimize();
  int across = 0;
  for (const auto& l : closer.loopEdges()) across += closer.keyframes()[l.from].agent != closer.keyframes()[l.to].agent;
  EXPECT_GE(across, 3);
  const Errors e = errors(closer, {truth, truth}, {"a", "b"});
  EXPECT_LT(e.worst_loop_position, 0.3);
  const double b_odometry = (odo_b.back().head<2>() - truth.back().head<2>()).norm();
  const Eigen::Vector3d b_final = closer.correct("b", 1000.0 + 0.1 * (truth.size() - 1), odo_b.back());
  EXPECT_GT(b_odometry, 0.4);
  EXPECT_LT((b_final.head<2>() - truth.back().head<2>()).norm(), 0.5 * b_odometry);
}

// The corridor loop driven once with drifting odometry, its loops closed: the graph the forced-edge tests start from.
void closeTheDriftingLoop(LaserLoopCloser* closer, const std::vector<Eigen::Vector3d>& truth) {
  std::mt19937 rng(7);
  feed(closer, "zerg1", 0.0, truth, driftingOdometry(truth, 0.1, 1.01, truth.front()), &rng);
  closer->optimize();
}

TEST(LaserLoopClosure, AForcedFalseMatchIsRejected) {
  const auto truth = loopPath(1.25);
  LaserLoopCloser closer;
  closeTheDriftingLoop(&closer, truth);
  const Errors before = errors(closer, {truth}, {"zerg1"});
  const size_t kept = closer.loopEdges().size();
  const int rejected = closer.stats().rejected_consistency;
  // A false match: the last keyframe "seen" 3 m from where an early one says, in a corridor that looks alike.
  const int last = static_cast<int>(closer.keyframes().size()) - 1;
  closer.addLoopEdge(20, last, Eigen::Vector3d(3.0, 0.0, 0.0));
  closer.optimize();
  EXPECT_EQ(closer.stats().rejected_consistency, rejected + 1);
  EXPECT_EQ(closer.loopEdges().size(), kept);
  for (const auto& l : closer.loopEdges()) EXPECT_FALSE(l.forced);
  const Errors after = errors(closer, {truth}, {"zerg1"});
  EXPECT_LT(after.max_position, before.max_position + 0.05);
}

TEST(LaserLoopClosure, TheFinalPassRemovesALoopEdgeSlightlyOff) {
  // A match 0.5 m off (a corridor's near miss; the graph bends to it, its residual about half that): the incremental
  // check (chi2 100) keeps it, the final pass at the end of the mission (chi2 16.3 in the converged graph) removes it.
  const auto truth = loopPath(1.25);
  LaserLoopCloser closer;
  closeTheDriftingLoop(&closer, truth);
  const Errors before = errors(closer, {truth}, {"zerg1"});
  const int last = static_cast<int>(closer.keyframes().size()) - 1;
  // The estimated relative pose of the two keyframes, 0.5 m off sideways in the first one's frame.
  const Eigen::Vector3d rel = rescue_common::relativePose(closer.keyframes()[20].pose, closer.keyframes()[last].pose);
  closer.addLoopEdge(20, last, rel + Eigen::Vector3d(0.0, 0.5, 0.0));
  const size_t with_it = closer.loopEdges().size();
  closer.optimize();
  ASSERT_EQ(closer.loopEdges().size(), with_it) << "the incremental check already removed it";
  closer.finish();
  EXPECT_GE(closer.stats().rejected_final, 1);
  for (const auto& l : closer.loopEdges()) EXPECT_FALSE(l.forced);
  const Errors after = errors(closer, {truth}, {"zerg1"});
  EXPECT_LT(after.max_position, before.max_position + 0.05);
}

TEST(LaserLoopClosure, TheHuberKernelLimitsWhatOneFalseEdgeBends) {
  // With the consistency check off, the kernel alone: the false edge bends the graph less than plain least squares.
  std::mt19937 rng(7);
  const auto truth = loopPath(1.25);
  const auto odo = driftingOdometry(truth, 0.1, 1.01, truth.front());
  auto run = [&](double huber) {
    LaserLoopClosureOptions o;
    o.huber_width = huber;
    o.max_loop_chi2 = std::numeric_limits<double>::infinity();
    LaserLoopCloser closer(o);
    std::mt19937 r(7);
    feed(&closer, "zerg1", 0.0, truth, odo, &r);
    closer.addLoopEdge(20, static_cast<int>(closer.keyframes().size()) - 1, Eigen::Vector3d(3.0, 0.0, 0.0));
    closer.optimize();
    return errors(closer, {truth}, {"zerg1"}).max_position;
  };
  const double robust = run(1.0), plain = run(0.0);
  std::printf("false edge kept: max error %.3f m with the Huber kernel, %.3f m without\n", robust, plain);
  EXPECT_LT(robust, 0.6 * plain) << "robust " << robust << " plain " << plain;
}

}  // namespace
}  // namespace rescue_slam
