// The options of the rescue_explore nodelets and the parameter sets declaring their keys once (name, field, range,
// unit); test_explore_node_options checks that each config/*.yaml equals these defaults. ROS-free.
#pragma once

#include <string>

#include "rescue_common/parameters.h"
#include "rescue_explore/local_explorer.h"
#include "rescue_explore/monitoring_agent.h"
#include "rescue_explore/topological_map.h"

namespace rescue_explore {

struct LocalExplorerNodeOptions {
  LocalExplorerOptions explorer;
  double control_period = 0.1;      // s (ROS time) between control steps
  double marker_period = 0.5;       // s (wall) between rviz markers and diagnostics of the state
  std::string odom_frame = "odom";  // prefixed with the agent's namespace
  std::string base_frame = "base_link";
  std::string team_file;             // team file (rescue_common/team.h): this agent's start heading north-aligns the
                                     // tags' pose memory; empty: odom is north-aligned (explorer.odom_heading)
  bool tag_memory = true;            // read and write the pose-memory section of the tags it visits
  bool deploy = true;                // release tags by the deployment policy (deploy_tag service)
  double deploy_verify_time = 2.0;   // s (ROS time) for the released tag's UID to be read back
  double max_pose_age = 0.5;         // s: a pose older than this (tf) stops the robot
  double goto_fail_time = 10.0;      // s without a path to a GotoRfid tag before the step fails
  double operator_yield_time = 0.5;  // s the explorer stays off the drive topic after an operator's command on it
  double frontier_radius = 2.0;      // m: a tag with an unvisited frontier this close is a frontier tag
  double frontier_report_distance = 1.5;  // m: the LRS tags this close to the robot are reported (1 Hz)
  double teammate_timeout = 3.0;  // s: a teammate pose ("teammates", from topo_map) older than this is forgotten
  std::string drive = "cmd_vel";  // cmd_vel (geometry_msgs/Twist: Zerg) | lurker_cmd (track relays: Lurker)
  double spin_rate = 0.4;         // rad/s: lurker_cmd spins on the spot for turn rates at least this high
};
rescue_common::ParameterSet<LocalExplorerNodeOptions> localExplorerParameters();

struct TopoMapNodeOptions {
  RobotTopoMapOptions map;
  double publish_period = 1.0;         // s (wall) between topo_graph, robot_rfid_position and markers
  std::vector<std::string> teammates;  // agents whose topo_graph is merged in (/<name>/topo_graph)
  std::string radio_links_topic;       // rescue_msgs/RadioLinks: merge a teammate's map only while linked; empty:
                                       // whenever it arrives (the radio transport itself is the gate)
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  std::string team_file;  // this agent's start heading north-aligns the edges
};
rescue_common::ParameterSet<TopoMapNodeOptions> topoMapParameters();

struct MonitoringAgentNodeOptions {
  MonitoringOptions monitor;
  std::string solver = "sequential_ga";  // greedy | assignment_ga | sequential_ga
  std::vector<std::string> robots;       // the robots it coordinates (their namespaces)
  double update_period = 0.5;            // s (ROS time) between the agent's checks (evaluations: monitor.period)
  std::string radio_links_topic;         // rescue_msgs/RadioLinks: a robot without a link to "station" is not sent
                                         // orders; empty: every robot is reachable
};
rescue_common::ParameterSet<MonitoringAgentNodeOptions> monitoringAgentParameters();

}  // namespace rescue_explore
