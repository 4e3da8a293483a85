// Slip classifier: features, tree evaluation and loading (including malformed files), the majority filter, the
// shipped model on obvious cases, and the slip-sensitive wheel odometry (slowest wheel, slip variance).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include <gtest/gtest.h>

#include "rescue_slam/slip_classifier.h"
#include "rescue_slam/wheel_odometry.h"

using rescue_slam::DecisionTree;
using rescue_slam::SlipClassifier;
using rescue_slam::SlipClassifierOptions;

namespace {
std::string writeTemp(const std::string& text) {
  char name[] = "/tmp/slip_tree_XXXXXX";
  const int fd = mkstemp(name);
  close(fd);
  std::ofstream(name) << text;
  return name;
}
// Slip if |dv_left| > 0.1 m/s.
DecisionTree leftTree() { return DecisionTree({{0, 0.1, 1, 2, 0}, {-1, 0, -1, -1, 0}, {-1, 0, -1, -1, 1}}); }
}  // namespace

TEST(SlipFeatures, DifferencesAndScaling) {
  // LF 0.5, RF 0.3, LR 0.2, RR 0.3: dv_left 0.3, dv_right 0, dv_front 0.2, dv_rear -0.1; mean 0.325.
  const auto f = rescue_slam::slipFeatures({0.5, 0.3, 0.2, 0.3});
  EXPECT_NEAR(f[0], 0.3, 1e-12);
  EXPECT_NEAR(f[1], 0.0, 1e-12);
  EXPECT_NEAR(f[2], 0.2, 1e-12);
  EXPECT_NEAR(f[3], 0.1, 1e-12);
  EXPECT_NEAR(f[4], 0.3 / 0.325, 1e-12);
  // Standing still: the scale floor of 0.05 m/s keeps the relative features finite.
  const auto g = rescue_slam::slipFeatures({0.01, 0.0, 0.0, 0.0});
  EXPECT_NEAR(g[4], 0.01 / 0.05, 1e-12);
}

TEST(DecisionTree, ClassifiesAndLoads) {
  const DecisionTree t = leftTree();
  double a[8] = {0.05, 0, 0, 0, 0, 0, 0, 0}, b[8] = {0.2, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(t.classify(a), 0);
  EXPECT_EQ(t.classify(b), 1);
  const std::string path = writeTemp(
      "features: [a, b, c, d, e, f, g, h]\nnodes:\n  - [0, 0.1, 1, 2, 0]\n  - [-1, 0, -1, -1, 0]\n  - [-1, 0, -1, -1, "
      "1]\n");
  const DecisionTree u = DecisionTree::loadYaml(path);
  EXPECT_EQ(u.size(), 3u);
  EXPECT_EQ(u.classify(b), 1);
  std::remove(path.c_str());
}

TEST(DecisionTree, RejectsMalformedFiles) {
  const std::string missing = writeTemp("features: [a]\n");
  EXPECT_THROW(DecisionTree::loadYaml(missing), std::runtime_error);
  // A child pointing backwards would loop forever.
  const std::string cycle = writeTemp("nodes:\n  - [0, 0.1, 0, 1, 0]\n  - [-1, 0, -1, -1, 1]\n");
  EXPECT_THROW(DecisionTree::loadYaml(cycle), std::runtime_error);
  const std::string feature =
      writeTemp("features: [a]\nnodes:\n  - [3, 0.1, 1, 2, 0]\n  - [-1, 0, -1, -1, 0]\n  - [-1, 0, -1, -1, 1]\n");
  EXPECT_THROW(DecisionTree::loadYaml(feature), std::runtime_error);
  EXPECT_THROW(DecisionTree::loadYaml("/nonexistent/slip_tree.yaml"), std::runtime_error);
  for (const auto& p : {missing, cycle, feature}) std::remove(p.c_str());
}

TEST(SlipClassifier, MajorityFilterNeedsThreeOfFive) {
  SlipClassifierOptions o;
  o.speed_window = 1;  // no averaging: each sample decides alone
  SlipClassifier c(leftTree(), o);
  const std::array<double, 4> slip{0.5, 0.3, 0.2, 0.3}, normal{0.3, 0.3, 0.3, 0.3};
  EXPECT_FALSE(c.update(slip));    // 1 of 1
  EXPECT_FALSE(c.update(normal));  // 1 of 2
  EXPECT_FALSE(c.update(slip));    // 2 of 3
  EXPECT_TRUE(c.update(slip));     // 3 of 4
  EXPECT_TRUE(c.rawDecision());
  EXPECT_TRUE(c.update(normal));   // 3 of 5 still
  EXPECT_FALSE(c.update(normal));  // 2 of 5
  // NaN speeds are ignored, not classified.
  EXPECT_FALSE(c.update({NAN, 0.3, 0.3, 0.3}));
}

TEST(SlipClassifier, ShippedModelSeparatesObviousCases) {
  const DecisionTree t = DecisionTree::loadYaml(RESCUE_SLAM_CONFIG_DIR "/slip_tree.yaml");
  ASSERT_GT(t.size(), 1u);
  // Four equal wheels at 0.3 m/s, straight: normal. One wheel spinning 50 % faster than the other three: slip.
  const auto normal = rescue_slam::slipFeatures({0.3, 0.3, 0.3, 0.3});
  const auto slip = rescue_slam::slipFeatures({0.45, 0.3, 0.3, 0.3});
  EXPECT_EQ(t.classify(normal.data()), 0);
  EXPECT_EQ(t.classify(slip.data()), 1);
}

TEST(WheelOdometry, UnderSlipTheSlowestWheelAndTheSlipVarianceApply) {
  rescue_slam::WheelOdometryOptions o;
  rescue_slam::WheelOdometry odo(o);
  // A tree that always says slip; no vote delay.
  SlipClassifierOptions so;
  so.speed_window = 1;
  so.vote_window = 1;
  so.vote_needed = 1;
  odo.setSlipClassifier(std::make_shared<SlipClassifier>(DecisionTree({{-1, 0, -1, -1, 1}}), so));
  odo.imuYaw(0.0, 0.0);
  odo.imuYaw(0.05, 0.0);
  rescue_slam::WheelIncrement inc;
  const double tpm = 10000;
  ASSERT_EQ(odo.encoders(0.0, {0, 0, 0, 0}, tpm, &inc), rescue_slam::WheelOdometry::Result::FIRST);
  // Wheels report 2.0, 1.5, 1.2, 1.0 cm: the slowest (1.0 cm) is the distance.
  ASSERT_EQ(odo.encoders(0.05, {200, 150, 120, 100}, tpm, &inc), rescue_slam::WheelOdometry::Result::OK);
  EXPECT_TRUE(inc.slip);
  EXPECT_NEAR(inc.d, 0.010, 1e-9);
  EXPECT_NEAR(inc.covariance(0, 0), 0.010 * o.sigma_d_slip * o.sigma_d_slip, 1e-12);
  // Reversing: the slowest magnitude with the sign of the mean.
  ASSERT_EQ(odo.encoders(0.10, {100, 50, 20, 0}, tpm, &inc), rescue_slam::WheelOdometry::Result::OK);
  EXPECT_NEAR(inc.d, -0.010, 1e-9);
}
