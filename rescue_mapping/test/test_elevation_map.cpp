// Elevation mapping: eq 5.9 by hand, each cell rule (first observation, gate and maximum rule, fusion), variance
// growth with motion, smoothing weights on a known patch, incremental against full smoothing, a ramp scanned by the
// tilted laser within a stated RMS, rolling without losing cells, the 3D pose tracker (eqs 5.19-5.25), and patches
// re-placed by corrected anchors.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "rescue_mapping/elevation_map.h"
#include "rescue_mapping/global_elevation.h"
#include "rescue_mapping/pose3d_tracker.h"
#include "ramp_world.h"

using namespace rescue_mapping;
using rescue_mapping_test::castToRamp;
using rescue_mapping_test::ramp;

namespace {
ElevationMapOptions smallMap() {
  ElevationMapOptions o;
  o.cell_size = 0.1;
  o.cells = 20;
  o.variance_per_meter = 0.01;
  o.variance_per_radian = 0.001;
  return o;
}
}  // namespace

TEST(ElevationMap, BeamToHeightIsEq59) {
  double var;
  const double a = 35.0 * M_PI / 180.0;
  const Eigen::Vector2d dz = beamToHeight(1.0, a, 0.45, 0.01, 0.5 * M_PI / 180.0, &var);
  EXPECT_NEAR(dz.x(), std::cos(a), 1e-12);
  EXPECT_NEAR(dz.y(), 0.45 - std::sin(a), 1e-12);
  const double sa = 0.5 * M_PI / 180.0;
  EXPECT_NEAR(var, std::pow(std::sin(a) * 0.01, 2) + std::pow(std::cos(a) * sa, 2), 1e-15);
}

TEST(ElevationMap, CellRulesOneByOne) {
  ElevationMap m(smallMap(), Eigen::Vector2d(1.0, 1.0));
  // First observation initialises.
  EXPECT_EQ(m.updateCell(5, 5, 0.10, 0.0004), ElevationMap::Update::INITIALISED);
  EXPECT_FLOAT_EQ(m.cell(5, 5).height, 0.10f);
  // Within the gate (|0.11 - 0.10| = 0.01 < 1 * 0.02): fused, eq 5.14: (s_z^2 h + s_h^2 z) / (s_z^2 + s_h^2).
  EXPECT_EQ(m.updateCell(5, 5, 0.11, 0.0004), ElevationMap::Update::FUSED);
  EXPECT_NEAR(m.cell(5, 5).height, 0.105, 1e-6);
  EXPECT_NEAR(m.cell(5, 5).variance, 0.0002, 1e-9);
  // Lower beyond the gate (sigma now 0.0141): ignored, estimate unchanged.
  EXPECT_EQ(m.updateCell(5, 5, 0.05, 0.0001), ElevationMap::Update::IGNORED);
  EXPECT_NEAR(m.cell(5, 5).height, 0.105, 1e-6);
  // Higher beyond the gate: the higher surface replaces the estimate with the observation's variance.
  EXPECT_EQ(m.updateCell(5, 5, 0.30, 0.0001), ElevationMap::Update::REPLACED);
  EXPECT_FLOAT_EQ(m.cell(5, 5).height, 0.30f);
  EXPECT_FLOAT_EQ(m.cell(5, 5).variance, 0.0001f);
}

TEST(ElevationMap, VarianceGrowsWithMotionSinceTheLastUpdate) {
  ElevationMap m(smallMap());
  m.updateCell(3, 3, 0.2, 0.0001);
  m.addMotion(2.0, -0.5);  // absolute values accumulate
  m.addMotion(-1.0, 0.5);
  // Eq 5.15: 0.0001 + 0.01 * 3 m + 0.001 * 1 rad.
  EXPECT_NEAR(m.inflatedVariance(3, 3), 0.0001 + 0.03 + 0.001, 1e-9);
  // The inflated variance (sigma 0.176 m) opens the gate: 0.1 m higher is now fused, not taken as a new surface.
  EXPECT_EQ(m.updateCell(3, 3, 0.3, 0.0001), ElevationMap::Update::FUSED);
  // After the update the cell is fresh again.
  EXPECT_NEAR(m.inflatedVariance(3, 3), m.cell(3, 3).variance, 1e-9);
  // Without the motion the same observation would have replaced it.
  ElevationMap n(smallMap());
  n.updateCell(3, 3, 0.2, 0.0001);
  EXPECT_EQ(n.updateCell(3, 3, 0.3, 0.0001), ElevationMap::Update::REPLACED);
}

TEST(ElevationMap, SmoothingWeightsOfEq517) {
  ElevationMap m(smallMap());
  // Centre h = 1 (var 1), one edge neighbour h = 2 (var 1), one diagonal h = 4 (var 0.5), the rest unknown.
  m.updateCell(10, 10, 1.0, 1.0);
  m.updateCell(11, 10, 2.0, 1.0);
  m.updateCell(11, 11, 4.0, 0.5);
  m.smoothAll();
  // Weights 1, 1/2, 1/(4 * 0.5) = 1/2: (1 + 1 + 2) / 2 = 2.
  EXPECT_NEAR(m.cell(10, 10).smoothed, 2.0, 1e-6);
  // An unknown cell next to known ones is filled; a cell with no known neighbour stays empty.
  EXPECT_FALSE(std::isnan(m.cell(12, 12).smoothed));
  EXPECT_NEAR(m.cell(12, 12).smoothed, 4.0, 1e-6);
  EXPECT_TRUE(std::isnan(m.cell(15, 15).smoothed));
}

TEST(ElevationMap, IncrementalSmoothingEqualsTheFullPass) {
  ElevationMap inc(smallMap()), full(smallMap());
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> cell(0, 19);
  std::uniform_real_distribution<double> h(0.0, 0.3);
  for (int round = 0; round < 5; ++round) {
    for (int k = 0; k < 30; ++k) {
      const int i = cell(rng), j = cell(rng);
      const double z = h(rng);
      inc.updateCell(i, j, z, 0.001);
      full.updateCell(i, j, z, 0.001);
    }
    const size_t recomputed = inc.updateSmoothing();
    EXPECT_LT(recomputed, 400u);
    full.smoothAll();
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i) {
        const float a = inc.cell(i, j).smoothed, b = full.cell(i, j).smoothed;
        EXPECT_EQ(std::isnan(a), std::isnan(b)) << i << "," << j;
        if (!std::isnan(b)) EXPECT_NEAR(a, b, 1e-6) << i << "," << j;
      }
  }
}

TEST(ElevationMap, RecenterKeepsCells) {
  ElevationMap m(smallMap(), Eigen::Vector2d(1.0, 1.0));  // origin (0, 0)
  EXPECT_NEAR(m.origin().x(), 0.0, 1e-12);
  int i, j;
  ASSERT_TRUE(m.cellOf(1.55, 0.45, &i, &j));
  m.updateCell(i, j, 0.25, 0.001);
  EXPECT_FALSE(m.recenterIfNear(1.0, 1.0, 0.3));
  EXPECT_TRUE(m.recenterIfNear(1.8, 1.0, 0.3));
  double h, var;
  ASSERT_TRUE(m.heightAt(1.55, 0.45, &h, &var));
  EXPECT_NEAR(h, 0.25, 1e-6);
  EXPECT_NEAR(m.origin().x(), 0.8, 1e-9);
  EXPECT_EQ(m.takeTouched().size(), 1u);  // the touched list moved with the map
}

TEST(ElevationMap, RampFromTheTiltedLaserWithinTwoCentimetres) {
  ElevationMapOptions o;
  o.cell_size = 0.05;
  o.cells = 120;
  ElevationMap m(o, Eigen::Vector2d(2.5, 0.0));
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double tilt = 35.0 * M_PI / 180.0;
  // The robot drives along +x at y = 0 from x = -1 to x = 3.5, its body pitched with the ramp under it; the laser
  // is 0.45 m above the ground, tilted 35 degrees down, 683 beams over 240 degrees.
  for (double x = -1.0; x < 3.5; x += 0.025) {
    const double slope = (ramp(x + 0.01) - ramp(x - 0.01)) / 0.02;
    const double pitch = -std::atan(slope);  // REP 103: climbing is nose up, negative pitch
    Eigen::Isometry3d sensor = Eigen::Isometry3d::Identity();
    sensor.translation() = Eigen::Vector3d(x, 0.0, ramp(x) + 0.45);
    sensor.linear() = Eigen::AngleAxisd(pitch + tilt, Eigen::Vector3d::UnitY()).toRotationMatrix();
    std::vector<float> ranges(683);
    const double amin = -2.0944, inc = 4.18879 / 682;
    for (int k = 0; k < 683; ++k) {
      const double b = amin + k * inc;
      const Eigen::Vector3d u = sensor.linear() * Eigen::Vector3d(std::cos(b), std::sin(b), 0.0);
      ranges[k] = static_cast<float>(castToRamp(sensor.translation(), u, 4.0) + 0.01 * noise(rng));
    }
    m.addMotion(0.025, 0.0);
    const auto s = m.insertScan(sensor, ranges, amin, inc);
    EXPECT_EQ(s.beams, 683);
  }
  // Over the ramp's cells (x in [1.2, 2.8], |y| < 0.8): the estimate is the surface within 2 cm.
  double sum = 0.0, bias = 0.0;
  int n = 0, mean_inside2 = 0;
  for (int j = 0; j < m.cells(); ++j)
    for (int i = 0; i < m.cells(); ++i) {
      const Eigen::Vector2d c = m.cellCenter(i, j);
      const ElevationCell& cell = m.cell(i, j);
      if (c.x() < 1.2 || c.x() > 2.8 || std::abs(c.y()) > 0.8 || !cell.known()) continue;
      const double e = cell.height - ramp(c.x());
      sum += e * e;
      bias += e;
      mean_inside2 += std::abs(cell.mean_height - ramp(c.x())) <= 2.0 * std::sqrt(cell.mean_variance);
      ++n;
    }
  ASSERT_GT(n, 300);
  const double rms = std::sqrt(sum / n);
  EXPECT_LT(rms, 0.02) << "RMS " << rms << " over " << n << " cells";
  // Calibration where the model's assumptions hold (exact poses, independent range noise): the mean surface of
  // every observation has its errors inside 2 sigma as often as a Gaussian would (95 %), neither much less
  // (overconfident) nor all (too cautious). Measured: 94 %.
  EXPECT_GT(static_cast<double>(mean_inside2) / n, 0.90) << mean_inside2 << " of " << n;
  EXPECT_LT(static_cast<double>(mean_inside2) / n, 0.99) << mean_inside2 << " of " << n;
  // The published height keeps the higher of disagreeing readings (eq 5.12, the maximum rule): biased upwards by
  // design, by a fraction of the observation noise (measured +7 mm), never downwards.
  EXPECT_GT(bias / n, 0.0);
  EXPECT_LT(bias / n, 0.015);
}

TEST(ElevationMap, BadScansChangeNothing) {
  ElevationMap m(smallMap(), Eigen::Vector2d(1.0, 1.0));
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  const std::vector<float> r(10, 1.0f);
  EXPECT_EQ(m.insertScan(bad, r, 0.0, 0.1).rejected, 10);
  Eigen::Isometry3d ok = Eigen::Isometry3d::Identity();
  ok.translation() = Eigen::Vector3d(1.0, 1.0, 0.5);
  const std::vector<float> nan(10, std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(m.insertScan(ok, nan, 0.0, 0.1).rejected, 10);
  EXPECT_EQ(m.modifiedCells(), 0u);
}

TEST(Pose3DTracker, ClimbsARampAndPropagatesEq524) {
  Pose3DTrackerOptions o;
  o.sigma_pitch = 0.01;
  o.sigma_yaw = 0.02;
  o.sigma_distance_per_meter = 0.1;
  Pose3DTracker t(o);
  const double phi = 0.2, theta = 0.5;
  t.predict(1.0, phi, theta);
  EXPECT_NEAR(t.position().x(), std::cos(theta) * std::cos(phi), 1e-12);
  EXPECT_NEAR(t.position().y(), std::sin(theta) * std::cos(phi), 1e-12);
  EXPECT_NEAR(t.position().z(), std::sin(phi), 1e-12);
  // Var(h) = (delta cos phi)^2 s_phi^2 + sin^2 phi s_delta^2.
  EXPECT_NEAR(t.covariance()(2, 2), std::pow(std::cos(phi) * 0.01, 2) + std::pow(std::sin(phi) * 0.1, 2), 1e-12);
  // The whole covariance against J diag(s^2) J^T with J by central differences of eq 5.19 in (phi, theta, delta).
  auto f = [](double ph, double th, double d) {
    return Eigen::Vector3d(d * std::cos(th) * std::cos(ph), d * std::sin(th) * std::cos(ph), d * std::sin(ph));
  };
  Eigen::Matrix3d j;
  const double e = 1e-6;
  j.col(0) = (f(phi + e, theta, 1.0) - f(phi - e, theta, 1.0)) / (2 * e);
  j.col(1) = (f(phi, theta + e, 1.0) - f(phi, theta - e, 1.0)) / (2 * e);
  j.col(2) = (f(phi, theta, 1.0 + e) - f(phi, theta, 1.0 - e)) / (2 * e);
  const Eigen::Matrix3d expected =
      j * Eigen::Vector3d(0.01 * 0.01, 0.02 * 0.02, 0.1 * 0.1).asDiagonal() * j.transpose();
  EXPECT_TRUE(t.covariance().isApprox(expected, 1e-6)) << t.covariance() << "\n" << expected;
  // A height observation with the same variance halves the height variance and moves halfway.
  const double p = t.covariance()(2, 2), h0 = t.position().z();
  ASSERT_TRUE(t.correctHeight(h0 + 0.1, p));
  EXPECT_NEAR(t.position().z(), h0 + 0.05, 1e-9);
  EXPECT_NEAR(t.covariance()(2, 2), 0.5 * p, 1e-12);
  EXPECT_FALSE(t.correctHeight(NAN, 1.0));
}

TEST(GlobalElevation, PatchesFollowTheirCorrectedAnchors) {
  // A box 0.2 m high at (2, 1) in truth. The robot's local map saw it at (2.3, 1) (its pose drifted by 0.3 m in x
  // after the tag read at truth (1, 1), believed at (1.3, 1)). Re-placed with the corrected anchor (1, 1), the box
  // is back where it belongs.
  ElevationMapOptions o = smallMap();
  o.cells = 40;
  ElevationMap local(o, Eigen::Vector2d(2.0, 2.0));
  for (double x = 2.2; x < 2.4; x += 0.05)
    for (double y = 0.9; y < 1.1; y += 0.05) {
      int i, j;
      ASSERT_TRUE(local.cellOf(x, y, &i, &j));
      local.updateCell(i, j, 0.2, 0.0001);
    }
  const auto patch = cutPatch(local, local.takeTouched(), "T1", Eigen::Vector3d(1.3, 1.0, 0.0));
  ASSERT_EQ(patch.cells.size(), 4u);
  GlobalElevationStats st;
  const ElevationMap global = mergePatches({patch}, {{"T1", Eigen::Vector3d(1.0, 1.0, 0.0)}}, o, &st);
  EXPECT_EQ(st.placed, 1u);
  double h, var;
  ASSERT_TRUE(global.heightAt(2.0, 1.0, &h, &var));
  EXPECT_NEAR(h, 0.2, 1e-6);
  EXPECT_FALSE(global.heightAt(2.35, 1.0, &h, &var));
  // A rotated anchor turns the patch with it: the box lies about 1 m ahead of the anchor; the anchor corrected to
  // (0, 0) facing +y puts it at (0, 1).
  const ElevationMap turned = mergePatches({patch}, {{"T1", Eigen::Vector3d(0.0, 0.0, M_PI / 2)}}, o, &st);
  ASSERT_TRUE(turned.heightAt(0.0, 1.0, &h, &var));
  EXPECT_NEAR(h, 0.2, 1e-6);
  // A patch whose anchor the graph does not know is left out.
  const ElevationMap none = mergePatches({patch}, {}, o, &st);
  EXPECT_EQ(st.missing_anchor, 1u);
}
