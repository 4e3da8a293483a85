// The options of the rescue_victim nodelets and the parameter sets declaring their keys once (name, field, range,
// unit); test_victim_node_options checks that each config/*.yaml equals these defaults. ROS-free.
#pragma once

#include <string>
#include <vector>

#include "rescue_common/parameters.h"
#include "rescue_victim/evidence.h"
#include "rescue_victim/registry.h"

namespace rescue_victim {

struct EvidenceExtractorNodeOptions {
  EvidenceExtractorNodeOptions() { extractor.face.rotations_per_frame = 1; }  // a stream: cycle the rotations
  ExtractorOptions extractor;
  std::vector<double> face_rotations{0.0, 90.0, -90.0};  // deg (0, 90, -90 supported): the cascade's image rotations
  // Faster than this and the camera moves (no motion evidence): a turn of 0.005 rad/s moves a 320 px image by half a
  // pixel between two frames at 2 Hz; more and every brick edge "moves".
  double moving_speed = 0.01;            // m/s
  double moving_turn_rate = 0.005;       // rad/s
  double max_pair_age = 0.25;            // s between a colour image and the thermal image paired with it
  double max_scan_age = 0.5;             // s between an image and the scan that places its evidence
  std::string odom_topic = "odom";       // its twist, when the pose tracker fills it in
  std::string odom_frame = "odom";       // the pose change odom <- base between images gates motion too
  std::string base_frame = "base_link";  // (both prefixed with the agent's namespace)
};
rescue_common::ParameterSet<EvidenceExtractorNodeOptions> evidenceExtractorParameters();

struct VictimDetectorNodeOptions {
  std::string model_file;           // the MRF model (config/victim_model.yaml); required
  std::string solver = "mincut";    // MAP by mincut (exact, fast) | lp (GLPK)
  double min_confidence = 0.5;      // a victim cluster needs a node at least this confident
  double cluster_distance = 0.6;    // m between victim frames of one detection
  int min_cluster_frames = 2;       // victim frames a detection needs (one alone is too often a Haar hit on a wall)
  double track_distance = 1.0;      // m: a detection this close to the last one of a track updates it
  double report_period = 2.0;       // s between reports of one track (the registry merges them)
  int crop_margin = 8;              // px around the evidence in the crops
  std::string odom_frame = "odom";  // prefixed with the agent's namespace
  std::string base_frame = "base_link";  // the robot's pose in odom goes with each report (prefixed too)
};
rescue_common::ParameterSet<VictimDetectorNodeOptions> victimDetectorParameters();

struct VictimRegistryNodeOptions {
  RegistryOptions registry;
  std::vector<std::string> agents;         // robots whose "/<agent>/victim/detections" are collected
  std::string database;                    // SQLite file of the registry ("": in memory only, lost on restart)
  std::string agent_topic_prefix;          // detections from "<prefix>/<agent>/victim/detections" ("": the agents'
                                           // own; the one-master demo hears the team link's copies under /link)
  std::string graph_topic = "rfid_graph";  // rescue_msgs/RfidGraph of RFID-SLAM (corrected tag positions)
  std::string corrected_path_topic = "corrected_path";  // nav_msgs/Path of RFID-SLAM per agent: "<agent>/<this>"
  std::string map_frame = "map";
  double publish_period = 1.0;  // s between victim lists and markers
  std::string team_file;        // the agents' starts (rescue_common/team.h; a scenario is one): a detection's odom
                                // position is placed in the map by its robot's start (odometry alone, "before
                                // RFID-SLAM"); empty, or an agent not in it: by tf (<agent>/odom -> map)
};
rescue_common::ParameterSet<VictimRegistryNodeOptions> victimRegistryParameters();

}  // namespace rescue_victim
