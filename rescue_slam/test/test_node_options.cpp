// Each shipped config/*.yaml holds exactly the nodelet's parameters, at the defaults of its options struct: the
// file a user copies and edits is the documentation of the defaults, and cannot drift from the code.
#include <gtest/gtest.h>

#include "rescue_slam/node_options.h"

namespace {
template <class O>
void expectFileEqualsDefaults(const std::string& file, const rescue_common::ParameterSet<O>& set) {
  const auto diff = rescue_common::compareWithDefaults(std::string(RESCUE_SLAM_CONFIG_DIR) + "/" + file, set);
  std::string all;
  for (const auto& d : diff) all += "\n  " + d;
  EXPECT_TRUE(diff.empty()) << file << ":" << all;
}
}  // namespace

TEST(NodeOptions, ShippedConfigsEqualTheDefaults) {
  expectFileEqualsDefaults("dead_reckoning.yaml", rescue_slam::deadReckoningParameters());
  expectFileEqualsDefaults("odometry_increments.yaml", rescue_slam::odometryIncrementsParameters());
  expectFileEqualsDefaults("sensor_relay.yaml", rescue_slam::sensorRelayParameters());
  expectFileEqualsDefaults("wheel_odometry.yaml", rescue_slam::wheelOdometryParameters());
  expectFileEqualsDefaults("pdr.yaml", rescue_slam::pdrParameters());
  expectFileEqualsDefaults("scan_matcher.yaml", rescue_slam::scanMatcherParameters());
  expectFileEqualsDefaults("visual_odometry.yaml", rescue_slam::visualOdometryParameters());
  expectFileEqualsDefaults("rfid_edge_estimator.yaml", rescue_slam::rfidEdgeEstimatorParameters());
  expectFileEqualsDefaults("rfid_slam_station.yaml", rescue_slam::rfidSlamStationParameters());
  expectFileEqualsDefaults("drfid_agent.yaml", rescue_slam::drfidAgentParameters());
}

TEST(NodeOptions, DefaultsPassTheirOwnChecks) {
  // Every default must be a value its declaration accepts (a range written too tight would refuse the defaults).
  auto check = [](const auto& set, const auto& defaults) {
    for (const auto& n : set.names()) {
      rescue_common::ParameterValue v;
      EXPECT_EQ(set.find(n)->check(set.get(defaults, n), &v), "") << set.owner() << "." << n;
    }
  };
  check(rescue_slam::scanMatcherParameters(), rescue_slam::ScanMatcherNodeOptions());
  check(rescue_slam::visualOdometryParameters(), rescue_slam::VisualOdometryNodeOptions());
  check(rescue_slam::drfidAgentParameters(), rescue_slam::DrfidAgentNodeOptions());
  check(rescue_slam::pdrParameters(), rescue_slam::PdrNodeOptions());
  check(rescue_slam::wheelOdometryParameters(), rescue_slam::WheelOdometryNodeOptions());
  check(rescue_slam::rfidSlamStationParameters(), rescue_slam::RfidSlamStationNodeOptions());
}
