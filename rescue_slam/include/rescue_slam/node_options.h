// The options of every rescue_slam nodelet: the core's options struct plus the node's own fields, and the
// parameter set that declares each key once (name, field, range, unit). The nodelets load them with
// rescue_common::loadParameters; test_node_options checks that each config/*.yaml equals these defaults.
// ROS-free.
#pragma once

#include <string>
#include <vector>

#include "rescue_common/parameters.h"
#include "rescue_slam/dead_reckoning.h"
#include "rescue_slam/odometry_increments.h"
#include "rescue_slam/heading_filter.h"
#include "rescue_slam/pedestrian_dead_reckoning.h"
#include "rescue_slam/rfid_slam.h"
#include "rescue_slam/rfid_slam_graph.h"
#include "rescue_slam/scan_matcher.h"
#include "rescue_slam/slip_classifier.h"
#include "rescue_slam/visual_odometry.h"
#include "rescue_slam/wheel_odometry.h"

namespace rescue_slam {

struct DeadReckoningNodeOptions {
  MotionNoiseOptions noise;
  std::string odom_frame = "odom";       // frame of the published pose; prefixed with the agent's tf_prefix
  std::string base_frame = "base_link";  // frame of the agent body; prefixed with the agent's tf_prefix
  bool publish_tf = true;                // broadcast odom -> base_link
};
rescue_common::ParameterSet<DeadReckoningNodeOptions> deadReckoningParameters();

// A generic robot's odometry (nav_msgs/Odometry) into increments (OdometryIncrements nodelet).
struct OdometryIncrementsNodeOptions {
  OdometryIncrementOptions increments;
  std::string base_frame = "base_link";  // frame_id of the increments; prefixed with the agent's tf_prefix
  double odometry_timeout = 5.0;         // s (ROS time) without odometry before diagnostics report an error
};
rescue_common::ParameterSet<OdometryIncrementsNodeOptions> odometryIncrementsParameters();

// A generic robot's sensors into the agent's frames (SensorRelay nodelet).
struct SensorRelayNodeOptions {
  bool imu = false;                                 // relay imu_in -> imu/data
  bool rfid = false;                                // relay rfid_in -> rfid/detections
  std::string default_frame_scan = "laser";         // for a scan without frame_id
  std::string default_frame_imu = "imu";            // for an IMU sample without frame_id
  std::string default_frame_rfid = "rfid_antenna";  // for a tag read without frame_id
};
rescue_common::ParameterSet<SensorRelayNodeOptions> sensorRelayParameters();

struct WheelOdometryNodeOptions {
  WheelOdometryOptions odometry;
  SlipClassifierOptions slip;
  std::string slip_model;  // path of the slip decision tree (YAML); empty: no slip detection
  // The IMU yaw through a gyro + compass filter that rejects magnetic disturbances (false: the IMU's own yaw).
  bool heading_filter = true;
  HeadingFilterOptions heading = xsensHeading();
  static HeadingFilterOptions xsensHeading() {
    HeadingFilterOptions h;
    h.compass_sigma = 0.5 * M_PI / 180.0;  // rad: the Xsens's own fused yaw
    return h;
  }
};
rescue_common::ParameterSet<WheelOdometryNodeOptions> wheelOdometryParameters();

struct PdrNodeOptions {
  PdrOptions pdr;
  double imu_timeout = 0.5;    // s of IMU silence reported as a gap
  bool heading_filter = true;  // the step heading through a gyro + compass filter (false: the IMU's compass yaw)
  HeadingFilterOptions heading;
};
rescue_common::ParameterSet<PdrNodeOptions> pdrParameters();

struct ScanMatcherNodeOptions {
  ScanMatcherOptions matcher;
  MotionNoiseOptions noise;              // of displacements that arrive without a covariance
  std::string odom_frame = "odom";       // prefixed with the agent's namespace
  std::string base_frame = "base_link";  // prefixed with the agent's namespace
  bool publish_tf = true;                // broadcast odom -> base_link
  double laser_tf_timeout = 0.5;         // s to wait for base_link -> laser before skipping a scan
  double max_odometry_wait = 1.0;        // s a scan waits for odometry up to its stamp (wheel odometry lags the laser)
  // The IMU's heading on "imu/data" aids the matcher's (scan_matcher.h): relative to its heading at the first aided
  // scan, with the heading filter's sigma. False: increments only.
  bool absolute_heading = true;
  double imu_timeout = 0.2;    // s: no IMU heading this close to a scan's stamp, no aid for that scan
  bool heading_filter = true;  // the IMU yaw through the gyro + compass filter, as the wheel odometry takes it
  HeadingFilterOptions heading = WheelOdometryNodeOptions::xsensHeading();
};
rescue_common::ParameterSet<ScanMatcherNodeOptions> scanMatcherParameters();

struct VisualOdometryNodeOptions {
  VisualOdometryOptions vo;
  double translational_speed = 0.25;  // m/s, v_T: the Lurker's speed on its relays (eq 3.16)
  double imu_timeout = 0.2;           // s: an older IMU yaw is not used
  std::string model;                  // path of the tile-coding motion classifier (required)
  bool heading_filter = true;         // the IMU yaw through a gyro + compass filter (false: the IMU's own yaw)
  HeadingFilterOptions heading = WheelOdometryNodeOptions::xsensHeading();
};
rescue_common::ParameterSet<VisualOdometryNodeOptions> visualOdometryParameters();

struct RfidEdgeEstimatorNodeOptions {
  RfidEdgeEstimatorOptions estimator;
  MotionNoiseOptions noise;  // of increments that arrive without a covariance
};
rescue_common::ParameterSet<RfidEdgeEstimatorNodeOptions> rfidEdgeEstimatorParameters();

struct RfidSlamStationNodeOptions {
  RfidSlamGraphOptions graph;
  std::string optimizer = "lm";  // lm: Levenberg-Marquardt (Gauss-Newton steps until one fails), gn: Gauss-Newton
  std::string team_file;         // the agents and their entry poses (rescue_common/team.h; required)
  std::string map_frame = "map";
  std::string odom_frame = "odom";  // the agents' odometry frames are <agent>/odom
  double path_period = 2.0;         // s between corrected-path updates when no edge arrives
  double tf_rate = 10.0;            // Hz of map -> <agent>/odom
  bool publish_tf = true;           // false: a second station beside the real one (the demo's perfect-link reference)
  // Where the agents' edges and odometry are heard: "<prefix>/<agent>/rfid/edges" and ".../odom". "": the agents'
  // own topics; the simulator's one-master demo puts the team link's copies under "/link".
  std::string agent_topic_prefix;
  // s (wall), at most one graph and marker publication per period: its marginal covariances cost O(n^2) in the
  // vertices, and a burst of edges after an outage must not queue a solve-and-publish each; the last state goes out
  // within one period.
  double graph_period = 0.5;
  int edge_queue = 10000;  // messages, per agent's edge subscription: a link's backlog arrives as one burst
  // s (wall) without a new edge after which the graph gets one full solve from the linear solution (0: never), so
  // that it depends on the edges alone and not on the order and batches a link delivered them in.
  double settle_after = 2.0;
  std::string database;  // the mission store (SQLite; rescue_slam/station_store.h); "": memory only
};
rescue_common::ParameterSet<RfidSlamStationNodeOptions> rfidSlamStationParameters();

struct DrfidAgentNodeOptions {
  int tag_memory_bytes = 180;    // bytes of the tag's DRFID section (rescue_common/tag_layout.h: 6 entries)
  double give_up_after = 3.0;    // s after its read before an edge whose tag could not be written is given up
  bool radio_exchange = true;    // exchange entries with agents in radio range
  double exchange_period = 2.0;  // s between broadcasts of the agent's entries (only when it learned something)
  std::string exchange_topic = "/drfid/exchange";
  std::string radio_links_topic;                  // rescue_msgs/RadioLinks; empty: every agent counts as linked
  std::vector<double> start_pose{0.0, 0.0, 0.0};  // the agent's start in the map (m, m, rad) without a team file
  std::string team_file;      // a team file whose entry for this agent gives its start (overrides start_pose)
  bool north_aligned = true;  // write edges in map axes, so that agents' edges join at shared tags
  bool tag_memory = true;     // read and write the tags' memory (false: the radio alone shares entries)
  std::string map_frame = "map";
};
rescue_common::ParameterSet<DrfidAgentNodeOptions> drfidAgentParameters();

}  // namespace rescue_slam
