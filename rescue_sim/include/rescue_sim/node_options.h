// The simulator nodelet's options and their parameter set (each key declared once); test_sim_core checks that
// config/simulator.yaml equals these defaults. ROS-free.
#pragma once

#include <string>
#include <vector>

#include "rescue_common/parameters.h"

namespace rescue_sim {

struct SimulatorNodeOptions {
  std::string scenario;                        // path of the scenario YAML (required)
  double realtime_factor = 0.0;                // sim seconds per wall second at most; 0 = as fast as possible
  bool publish_images = true;                  // colour and thermal camera images
  bool publish_side_images = true;             // the Lurker's side camera (its visual odometry needs it)
  bool publish_truth_tf = true;                // tf map -> sim/<agent> (ground truth)
  bool publish_start_transforms = true;        // static map -> <agent>/odom at the start pose (known-start assumption)
  bool shutdown_when_finished = false;         // end the process when the scenario's duration is reached
  double start_delay = 1.0;                    // wall s to wait after advertising, so that subscribers can connect
  double markers_period = 1.0;                 // sim s between /sim/markers messages
  int seed = -1;                               // override the scenario's seed if >= 0
  double duration = -1.0;                      // override the scenario's duration (s) if > 0
  std::vector<std::string> truth_odom_agents;  // agents whose odom -> base_link comes from ground truth
  std::vector<std::string> device_agents;      // agents whose devices are emulated: their device topics, cmd_vel,
                                               // lurker_cmd and tag services under /<agent>/device/
  // Pacing by the consumers (rescue_common/ros_pace.h): the simulator does not run further ahead of a consumer's
  // input than its lead, so that what the stack computes does not depend on how loaded the machine is.
  bool pace = false;
  double pace_max_lead = 0.3;         // sim s a consumer may lag behind the data sent to it (unless it asks less)
  double pace_timeout = 2.0;          // wall s a consumer may hold the simulator; then not waited for until it moves on
  double first_wait = 10.0;           // wall s, at most, to wait before the first step for the consumers named
  std::vector<std::string> wait_for;  // in pace_nodes to report (all nodes up, so that none misses the start)
  // Topics of the simulator's that must have a subscriber before the first step (a recorder's: rosbag record
  // subscribes a little after the topics appear, and would miss the start of the run).
  std::vector<std::string> wait_for_subscribers;
};

rescue_common::ParameterSet<SimulatorNodeOptions> simulatorParameters();

}  // namespace rescue_sim
