// Each shipped config/*.yaml holds exactly the nodelet's parameters, at the defaults of its options struct.
#include <gtest/gtest.h>

#include "rescue_drivers/node_options.h"

namespace {
template <class O>
void expectFileEqualsDefaults(const std::string& file, const rescue_common::ParameterSet<O>& set) {
  const auto diff = rescue_common::compareWithDefaults(std::string(RESCUE_DRIVERS_CONFIG_DIR) + "/" + file, set);
  std::string all;
  for (const auto& d : diff) all += "\n  " + d;
  EXPECT_TRUE(diff.empty()) << file << ":" << all;
}
}  // namespace

TEST(NodeOptions, ShippedConfigsEqualTheDefaults) {
  expectFileEqualsDefaults("hokuyo.yaml", rescue_drivers::hokuyoParameters());
  expectFileEqualsDefaults("xsens.yaml", rescue_drivers::xsensParameters());
  expectFileEqualsDefaults("rfid_reader.yaml", rescue_drivers::rfidReaderParameters());
  expectFileEqualsDefaults("mcu.yaml", rescue_drivers::mcuParameters());
  expectFileEqualsDefaults("joy.yaml", rescue_drivers::joyParameters());
  expectFileEqualsDefaults("teleop.yaml", rescue_drivers::teleopParameters());
  expectFileEqualsDefaults("thermaleye.yaml", rescue_drivers::thermalEyeParameters());
}
