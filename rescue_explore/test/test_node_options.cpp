// The shipped config/local_explorer.yaml holds exactly the nodelet's parameters, at the defaults of its options.
#include <gtest/gtest.h>

#include "rescue_common/tag_layout.h"
#include "rescue_explore/node_options.h"
#include "rescue_explore/pose_memory.h"

TEST(NodeOptions, ShippedConfigEqualsTheDefaults) {
  const auto diff = rescue_common::compareWithDefaults(std::string(RESCUE_EXPLORE_CONFIG_DIR) + "/local_explorer.yaml",
                                                       rescue_explore::localExplorerParameters());
  std::string all;
  for (const auto& d : diff) all += "\n  " + d;
  EXPECT_TRUE(diff.empty()) << all;
}

TEST(NodeOptions, TheTagLayoutLeavesRoomForThePoseMemory) {
  // 76 bytes after the DRFID section: 34 cells of 2 bytes after the 8-byte header.
  EXPECT_EQ(rescue_common::kPoseMemorySectionBytes, 76);
  EXPECT_EQ(rescue_explore::PoseMemory::capacity(rescue_common::kPoseMemorySectionBytes), 34);
}

TEST(NodeOptions, ShippedTopoMapAndMonitoringConfigsEqualTheDefaults) {
  for (const auto& diff :
       {rescue_common::compareWithDefaults(std::string(RESCUE_EXPLORE_CONFIG_DIR) + "/topo_map.yaml",
                                           rescue_explore::topoMapParameters()),
        rescue_common::compareWithDefaults(std::string(RESCUE_EXPLORE_CONFIG_DIR) + "/monitoring_agent.yaml",
                                           rescue_explore::monitoringAgentParameters())}) {
    std::string all;
    for (const auto& d : diff) all += "\n  " + d;
    EXPECT_TRUE(diff.empty()) << all;
  }
  // The solver name is checked against the planners' own list.
  EXPECT_NO_THROW(rescue_explore::solverFromName(rescue_explore::MonitoringAgentNodeOptions{}.solver));
}
