// The elevation-mapping pipeline (ElevationMapper, what the nodelet and the benches run): inputs it must refuse or
// wait for, a robot driving over a ramp with its tilted laser (the map and the robot's height against the truth),
// and the patches cut at RFID reads, re-placed in the global map by the corrected trajectory.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "rescue_mapping/elevation_mapper.h"
#include "ramp_world.h"

using namespace rescue_mapping;
using rescue_mapping_test::castToRamp;
using rescue_mapping_test::ramp;

namespace {

constexpr double kTilt = 35.0 * M_PI / 180.0;

// The laser 0.45 m above base_link, tilted 35 degrees down.
Eigen::Isometry3d mount() {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.translation() = Eigen::Vector3d(0.0, 0.0, 0.45);
  m.linear() = Eigen::AngleAxisd(kTilt, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return m;
}

// 683 beams over 240 degrees from the true pose of a robot at x on the ramp (its body pitched with the slope).
std::vector<float> scanAt(double x, std::mt19937* rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  const double slope = (ramp(x + 0.01) - ramp(x - 0.01)) / 0.02;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = Eigen::Vector3d(x, 0.0, ramp(x));
  base.linear() = Eigen::AngleAxisd(-std::atan(slope), Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Isometry3d sensor = base * mount();
  std::vector<float> ranges(683);
  for (int k = 0; k < 683; ++k) {
    const double b = -2.0944 + k * 4.18879 / 682;
    const Eigen::Vector3d u = sensor.linear() * Eigen::Vector3d(std::cos(b), std::sin(b), 0.0);
    ranges[k] = static_cast<float>(castToRamp(sensor.translation(), u, 4.0) + noise(*rng));
  }
  return ranges;
}

ElevationMapperOptions options() {
  ElevationMapperOptions o;
  o.map.cells = 160;  // 8 m: the whole drive, no rolling
  return o;
}

}  // namespace

TEST(ElevationMapper, ScansWaitForTheOdometryAndAttitudeOfTheirTime) {
  ElevationMapper m(options());
  const std::vector<float> r(683, 1.0f);
  const double amin = -2.0944, inc = 4.18879 / 682;
  EXPECT_EQ(m.addScan(1.0, mount(), r, amin, inc, 0.02, 4.0), ElevationMapper::ScanResult::WAITING);
  EXPECT_TRUE(m.addOdometry(1.0, Eigen::Vector3d(0, 0, 0)));
  EXPECT_EQ(m.addScan(1.0, mount(), r, amin, inc, 0.02, 4.0), ElevationMapper::ScanResult::WAITING);
  EXPECT_FALSE(m.addAttitude(1.0, std::nan(""), 0.0));
  EXPECT_TRUE(m.addAttitude(1.0, 0.0, 0.0));
  EXPECT_FALSE(m.addOdometry(2.0, Eigen::Vector3d(std::nan(""), 0, 0)));
  EXPECT_FALSE(m.addOdometry(0.5, Eigen::Vector3d(0, 0, 0))) << "older than the last sample";
  // A scan after the newest odometry waits for it; the odometry arriving later (at 1.2 s, the robot 0.2 m on)
  // places it at the pose of its own time, interpolated: 0.1 m.
  EXPECT_EQ(m.addScan(1.1, mount(), r, amin, inc, 0.02, 4.0), ElevationMapper::ScanResult::QUEUED);
  EXPECT_EQ(m.addScan(1.05, mount(), r, amin, inc, 0.02, 4.0), ElevationMapper::ScanResult::BAD) << "not newer";
  EXPECT_EQ(m.stats().out_of_order, 1u);
  EXPECT_EQ(m.addScan(1.2, mount(), r, std::nan(""), 0.1, 0.02, 4.0), ElevationMapper::ScanResult::BAD);
  EXPECT_TRUE(m.takeProcessed().empty());
  EXPECT_EQ(m.queued(), 1u);
  EXPECT_TRUE(m.addOdometry(1.2, Eigen::Vector3d(0.2, 0, 0)));
  EXPECT_EQ(m.queued(), 1u) << "the attitude has not reached it yet";
  EXPECT_TRUE(m.addAttitude(1.2, 0.0, 0.0));
  auto done = m.takeProcessed();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].result, ElevationMapper::ScanResult::INSERTED);
  EXPECT_DOUBLE_EQ(done[0].t, 1.1);
  EXPECT_NEAR(done[0].base.translation().x(), 0.1, 1e-9);
  EXPECT_TRUE(m.started());
  // Odometry that stops: a scan waits max_wait, then goes without it (skipped when none is within max_scan_age).
  EXPECT_TRUE(m.addAttitude(5.0, 0.0, 0.0));
  EXPECT_EQ(m.addScan(3.0, mount(), r, amin, inc, 0.02, 4.0), ElevationMapper::ScanResult::QUEUED);
  EXPECT_EQ(m.addScan(4.1, mount(), r, amin, inc, 0.02, 4.0), ElevationMapper::ScanResult::QUEUED);
  done = m.takeProcessed();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].result, ElevationMapper::ScanResult::STALE);
  EXPECT_EQ(m.stats().waiting, 2u);
  EXPECT_EQ(m.stats().stale, 1u);
  EXPECT_EQ(m.stats().bad_input, 3u);  // NaN attitude, NaN odometry, a NaN scan angle
  EXPECT_EQ(m.addScan(2.0, mount(), r, amin, inc, 0.02, 4.0), ElevationMapper::ScanResult::BAD)
      << "older than one taken";
  EXPECT_EQ(m.stats().out_of_order, 2u);
}

TEST(ElevationMapper, DrivesOverARampAndMapsIt) {
  ElevationMapper m(options());
  std::mt19937 rng(3);
  double t = 0.0;
  // From x = -1 to 3.6 at 0.25 m/s, a scan every 0.1 s; odometry gives the planar position (the surface distance
  // is what the tracks measure, so the planar odometry runs along the slope), the IMU the pitch of the slope.
  for (double s = -1.0; s < 3.6; s += 0.025, t += 0.1) {
    const double x = s;
    const double slope = (ramp(x + 0.01) - ramp(x - 0.01)) / 0.02;
    ASSERT_TRUE(m.addOdometry(t, Eigen::Vector3d(x, 0.0, 0.0)));
    ASSERT_TRUE(m.addAttitude(t, 0.0, -std::atan(slope)));
    ASSERT_EQ(m.addScan(t, mount(), scanAt(x, &rng), -2.0944, 4.18879 / 682, 0.02, 4.0),
              ElevationMapper::ScanResult::INSERTED);
  }
  // The robot's height at the end: on the top of the ramp (0.3 m), within the integration error of 2.5 cm steps.
  EXPECT_NEAR(m.tracker().position().z(), 0.3, 0.03);
  EXPECT_NEAR(m.basePose().translation().z(), m.tracker().position().z(), 1e-12);
  // The ramp's cells within 3 cm RMS (the robot's own height error adds to the sensor's).
  const ElevationMap& map = m.map();
  double sum = 0.0;
  int n = 0;
  for (int j = 0; j < map.cells(); ++j)
    for (int i = 0; i < map.cells(); ++i) {
      const Eigen::Vector2d c = map.cellCenter(i, j);
      if (c.x() < 1.2 || c.x() > 2.8 || std::abs(c.y()) > 0.8 || !map.cell(i, j).known()) continue;
      const double e = map.cell(i, j).height - ramp(c.x());
      sum += e * e;
      ++n;
    }
  ASSERT_GT(n, 300);
  EXPECT_LT(std::sqrt(sum / n), 0.03) << "over " << n << " cells";
  EXPECT_GT(m.stats().corrections, 0u) << "the map under the robot never corrected its height";
}

TEST(ElevationMapper, PatchesFollowTheCorrectedTrajectory) {
  ElevationMapper m(options());
  std::mt19937 rng(5);
  double t = 0.0;
  for (double x = -1.0; x < 3.6; x += 0.05, t += 0.2) {
    const double slope = (ramp(x + 0.01) - ramp(x - 0.01)) / 0.02;
    m.addOdometry(t, Eigen::Vector3d(x, 0.0, 0.0));
    m.addAttitude(t, 0.0, -std::atan(slope));
    m.addScan(t, mount(), scanAt(x, &rng), -2.0944, 4.18879 / 682, 0.02, 4.0);
    if (std::abs(x - 0.0) < 0.026) ASSERT_TRUE(m.anchor("T1", t));  // a tag read at x = 0
  }
  EXPECT_EQ(m.patches(), 1u);
  EXPECT_FALSE(m.anchor("T2", t + 10.0)) << "no odometry near that time";
  EXPECT_EQ(m.stats().anchors_unplaced, 1u);
  // The station found the robot 0.5 m further north than its odometry all along: every patch moves with it.
  auto corrected = [](double tt, Eigen::Vector3d* p) {
    const double x = -1.0 + 0.05 * tt / 0.2;
    *p = Eigen::Vector3d(x, 0.5, 0.0);
    return true;
  };
  GlobalElevationStats st;
  const ElevationMap global = m.mergeGlobal(corrected, &st);
  EXPECT_EQ(st.placed, 2u);  // the start's patch and T1's (the one being built)
  double h, var;
  ASSERT_TRUE(global.heightAt(2.0, 0.5, &h, &var));
  EXPECT_NEAR(h, ramp(2.0), 0.03);
  // Without the corrections of the anchors nothing is placed.
  const ElevationMap none = m.mergeGlobal([](double, Eigen::Vector3d*) { return false; }, &st);
  EXPECT_EQ(st.placed, 0u);
  EXPECT_EQ(st.missing_anchor, 2u);
}
