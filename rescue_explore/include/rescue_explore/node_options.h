// The options of the rescue_explore nodelets and the parameter sets declaring their keys once (name, field, range,
// unit); test_explore_node_options checks that each config/*.yaml equals these defaults. ROS-free.
#pragma once

#include <string>

#include "rescue_common/parameters.h"
#include "rescue_explore/local_explorer.h"

namespace rescue_explore {

struct LocalExplorerNodeOptions {
  LocalExplorerOptions explorer;
  double control_period = 0.1;      // s (ROS time) between control steps
  double marker_period = 0.5;       // s (wall) between rviz markers and diagnostics of the state
  std::string odom_frame = "odom";  // prefixed with the agent's namespace
  std::string base_frame = "base_link";
  std::string team_file;            // team file (rescue_common/team.h): this agent's start heading north-aligns the
                                    // tags' pose memory; empty: odom is north-aligned (explorer.odom_heading)
  bool tag_memory = true;           // read and write the pose-memory section of the tags it visits
  bool deploy = true;               // release tags by the deployment policy (deploy_tag service)
  double deploy_verify_time = 2.0;  // s (ROS time) for the released tag's UID to be read back
  double max_pose_age = 0.5;        // s: a pose older than this (tf) stops the robot
};
rescue_common::ParameterSet<LocalExplorerNodeOptions> localExplorerParameters();

}  // namespace rescue_explore
