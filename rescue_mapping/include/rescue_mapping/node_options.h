// The options of every rescue_mapping nodelet and the parameter sets declaring their keys once (name, field,
// range, unit); test_node_options checks that each config/*.yaml equals these defaults. ROS-free.
#pragma once

#include <string>
#include <vector>

#include "rescue_common/parameters.h"
#include "rescue_mapping/elevation_mapper.h"
#include "rescue_mapping/occupancy_grid.h"

namespace rescue_mapping {

struct ElevationMapperNodeOptions {
  ElevationMapperOptions mapper;
  double publish_period = 1.0;      // s between elevation_map / elevation_cloud messages (incremental smoothing)
  double global_period = 5.0;       // s between merges of the global map (0: never)
  std::string odom_frame = "odom";  // prefixed with the agent's namespace
  std::string base_frame = "base_link";
  std::string map_frame = "/map";    // global (leading slash: not prefixed)
  std::string corrected_path_topic;  // "": /station/<agent>/corrected_path
  std::string image_prefix;          // PNGs <prefix>_height.png, ... ("": none)
  double image_period = 0.0;         // s between image writes (0: at shutdown only)
  double image_height_min = -0.05;   // m, colour scale of the height images
  double image_height_max = 0.40;    // m
};
rescue_common::ParameterSet<ElevationMapperNodeOptions> elevationMapperParameters();

struct LocalGridNodeOptions {
  OccupancyGridOptions grid;     // width and height follow from size / resolution
  double size = 4.0;             // m, side of the square grid centred on the robot
  double inflation_sigma = 0.2;  // m, Gaussian of the planning copy (about half the robot's width)
  double publish_period = 0.5;   // s
  double max_tf_wait = 1.0;      // s (ROS time) a scan waits for the odometry at its stamp
  std::string odom_frame = "odom";
  // Operators' annotations (rescue_msgs/MapAnnotationArray, map frame) burnt into local_costmap ("": none).
  std::string annotations_topic = "/station/map_annotations";
  std::string map_frame = "map";
  int hazard_cost = 70;  // 0..100: the least cost of a cell in a HAZARD area
};
rescue_common::ParameterSet<LocalGridNodeOptions> localGridParameters();

struct MapAnnotationsNodeOptions {
  std::string file;  // YAML file of the annotations ("": memory only); station.launch passes one
  std::string map_frame = "map";
};
rescue_common::ParameterSet<MapAnnotationsNodeOptions> mapAnnotationsParameters();

struct GlobalGridNodeOptions {
  double resolution = 0.05;  // m per cell
  double p_occupied = 0.8;
  double p_free = 0.2;
  double render_period = 10.0;     // s between renders from the corrected trajectories
  double keyframe_distance = 0.3;  // m a robot moves before its next scan is kept
  double keyframe_angle = 0.2;     // rad
  double max_range = 5.6;          // m; readings beyond count as no return
  std::string save_prefix;         // <prefix>.pgm, .yaml (map_server) and .png at each render ("": none)
  std::string map_frame = "map";
  std::string path_namespace = "/station";  // corrected paths on <path_namespace>/<robot>/corrected_path
  std::vector<std::string> robots;          // the robots whose scans are mapped; empty: the robots of team_file
  std::string team_file;                    // rescue_common/team.h (pedestrians are skipped)
  // Laser loop closure (rescue_slam LaserLoopCloser) over the keyframes placed by the corrected paths.
  bool loop_closure = true;
  double loop_closure_period = 60.0;  // s between loop-closure runs (in their own thread, at low priority)
  // The path edges' covariance: the growth of the robot's own odometry covariance (/<robot>/odom) between the two
  // keyframes; without it (false, or no odometry message near a keyframe) this model:
  bool loop_odometry_covariance = true;
  double loop_sigma_d = 0.05;      // m/sqrt(m): odometry between keyframes (the path edges)
  double loop_sigma_theta = 0.02;  // rad/sqrt(m)
  // The corrected paths as priors, one every 5 m of travel: position sigma the robot's odometry's at the keyframe
  // (loop_odometry_covariance) within [loop_prior_min_sigma_xy, loop_prior_sigma_xy]; without it, loop_prior_sigma_xy.
  double loop_prior_sigma_xy = 1.0;       // m
  double loop_prior_min_sigma_xy = 0.05;  // m
  double loop_prior_sigma_theta = 0.1;    // rad
  double loop_candidate_radius = 5.0;     // m between keyframe estimates for a loop candidate
  double loop_search_xy = 2.0;            // m, half-width of the match's search window
  double loop_min_score = 0.6;            // mean likelihood-field value for a loop edge
};
rescue_common::ParameterSet<GlobalGridNodeOptions> globalGridParameters();

struct OctomapBuilderNodeOptions {
  double resolution = 0.05;    // m, OcTree leaf size
  double max_range = 4.0;      // m, longer readings are not inserted
  int sweep_scans = 20;        // scans per published sweep_cloud
  double marker_period = 2.0;  // s between octomap_markers
  double save_period = 30.0;   // s between .bt saves (and at shutdown)
  std::string bt_path;         // .bt file ("": not saved)
  std::string base_frame = "base_link";
};
rescue_common::ParameterSet<OctomapBuilderNodeOptions> octomapBuilderParameters();

}  // namespace rescue_mapping
