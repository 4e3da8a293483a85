#include "rescue_mapping/node_options.h"

#include <cmath>

namespace rescue_mapping {

rescue_common::ParameterSet<ElevationMapperNodeOptions> elevationMapperParameters() {
  using O = ElevationMapperNodeOptions;
  rescue_common::ParameterSet<O> p("elevation_mapper");
  auto map = [](auto member) {
    return [member](O & o) -> auto& { return o.mapper.map.*member; };
  };
  auto tracker = [](auto member) {
    return [member](O & o) -> auto& { return o.mapper.tracker.*member; };
  };
  using M = ElevationMapOptions;
  using T = Pose3DTrackerOptions;
  const double deg = M_PI / 180.0;
  p.add<double>("cell_size", map(&M::cell_size)).positive().unit("m");
  p.add<int>("cells", map(&M::cells)).range(3, 10000).unit("cells per side");
  p.add<double>("gate_c", map(&M::gate_c)).positive();
  p.add<bool>("gate_with_observation_variance", map(&M::gate_with_observation_variance));
  p.add<double>("sigma_range", map(&M::sigma_range)).min(0.0).unit("m");
  p.add<double>("sigma_tilt_deg", map(&M::sigma_tilt)).range(0.0, 90.0).scale(deg).unit("deg");
  p.add<double>("variance_per_meter", map(&M::variance_per_meter)).min(0.0).unit("m^2/m");
  p.add<double>("variance_per_radian", map(&M::variance_per_radian)).min(0.0).unit("m^2/rad");
  p.add<double>("range_min", map(&M::range_min)).min(0.0).unit("m");
  p.add<double>("range_max", map(&M::range_max)).positive().unit("m");
  p.add<double>("sigma_pitch_deg", tracker(&T::sigma_pitch)).range(0.0, 90.0).scale(deg).unit("deg");
  p.add<double>("sigma_yaw_deg", tracker(&T::sigma_yaw)).range(0.0, 180.0).scale(deg).unit("deg");
  p.add<double>("sigma_distance_per_meter", tracker(&T::sigma_distance_per_meter)).min(0.0).unit("m/m");
  p.add<bool>("height_correction", [](O& o) -> bool& { return o.mapper.height_correction; });
  p.add<double>("correction_gate", tracker(&T::correction_gate)).positive().unit("sigmas");
  p.add<double>("ground_max_spread", tracker(&T::ground_max_spread)).min(0.0).unit("m");
  p.add<double>("recenter_margin", [](O& o) -> double& { return o.mapper.recenter_margin; }).min(0.0).unit("m");
  p.add("publish_period", &O::publish_period).positive().unit("s");
  p.add("global_period", &O::global_period).min(0.0).unit("s");
  p.add<double>("max_scan_age", [](O& o) -> double& { return o.mapper.max_scan_age; }).positive().unit("s");
  p.add<double>("max_wait", [](O& o) -> double& { return o.mapper.max_wait; }).min(0.0).unit("s");
  p.add("odom_frame", &O::odom_frame);
  p.add("base_frame", &O::base_frame);
  p.add("map_frame", &O::map_frame);
  p.add("corrected_path_topic", &O::corrected_path_topic).optional();
  p.add("image_prefix", &O::image_prefix);
  p.add("image_period", &O::image_period).min(0.0).unit("s");
  p.add("image_height_min", &O::image_height_min).unit("m");
  p.add("image_height_max", &O::image_height_max).unit("m");
  return p;
}

rescue_common::ParameterSet<LocalGridNodeOptions> localGridParameters() {
  using O = LocalGridNodeOptions;
  using G = OccupancyGridOptions;
  rescue_common::ParameterSet<O> p("local_grid");
  p.add("resolution", &O::grid, &G::resolution).positive().unit("m");
  p.add("size", &O::size).positive().unit("m");
  p.add("p_occupied", &O::grid, &G::p_occupied).range(0.5, 1.0);
  p.add("p_free", &O::grid, &G::p_free).range(0.0, 0.5);
  p.add("log_odds_clamp", &O::grid, &G::log_odds_clamp).positive();
  p.add("inflation_sigma", &O::inflation_sigma).min(0.0).unit("m");
  p.add("publish_period", &O::publish_period).positive().unit("s");
  p.add("max_tf_wait", &O::max_tf_wait).min(0.0).unit("s");
  p.add("odom_frame", &O::odom_frame);
  p.add("annotations_topic", &O::annotations_topic);
  p.add("map_frame", &O::map_frame);
  p.add("hazard_cost", &O::hazard_cost).range(0, 100);
  return p;
}

rescue_common::ParameterSet<MapAnnotationsNodeOptions> mapAnnotationsParameters() {
  using O = MapAnnotationsNodeOptions;
  rescue_common::ParameterSet<O> p("map_annotations");
  p.add("file", &O::file);
  p.add("map_frame", &O::map_frame);
  return p;
}

rescue_common::ParameterSet<GlobalGridNodeOptions> globalGridParameters() {
  using O = GlobalGridNodeOptions;
  rescue_common::ParameterSet<O> p("global_grid");
  p.add("resolution", &O::resolution).positive().unit("m");
  p.add("p_occupied", &O::p_occupied).range(0.5, 1.0);
  p.add("p_free", &O::p_free).range(0.0, 0.5);
  p.add("render_period", &O::render_period).positive().unit("s");
  p.add("keyframe_distance", &O::keyframe_distance).min(0.0).unit("m");
  p.add("keyframe_angle", &O::keyframe_angle).min(0.0).unit("rad");
  p.add("max_range", &O::max_range).positive().unit("m");
  p.add("save_prefix", &O::save_prefix);
  p.add("map_frame", &O::map_frame);
  p.add("path_namespace", &O::path_namespace);
  p.add("robots", &O::robots).optional();
  p.add("team_file", &O::team_file).optional();
  p.add("loop_closure", &O::loop_closure);
  p.add("loop_closure_period", &O::loop_closure_period).positive().unit("s");
  p.add("loop_odometry_covariance", &O::loop_odometry_covariance);
  p.add("loop_sigma_d", &O::loop_sigma_d).positive().unit("m/sqrt(m)");
  p.add("loop_sigma_theta", &O::loop_sigma_theta).positive().unit("rad/sqrt(m)");
  p.add("loop_prior_sigma_xy", &O::loop_prior_sigma_xy).positive().unit("m");
  p.add("loop_prior_min_sigma_xy", &O::loop_prior_min_sigma_xy).positive().unit("m");
  p.add("loop_prior_sigma_theta", &O::loop_prior_sigma_theta).positive().unit("rad");
  p.add("loop_candidate_radius", &O::loop_candidate_radius).positive().unit("m");
  p.add("loop_search_xy", &O::loop_search_xy).positive().unit("m");
  p.add("loop_min_score", &O::loop_min_score).range(0.0, 1.0);
  return p;
}

rescue_common::ParameterSet<OctomapBuilderNodeOptions> octomapBuilderParameters() {
  using O = OctomapBuilderNodeOptions;
  rescue_common::ParameterSet<O> p("octomap_builder");
  p.add("resolution", &O::resolution).positive().unit("m");
  p.add("max_range", &O::max_range).positive().unit("m");
  p.add("sweep_scans", &O::sweep_scans).min(1).unit("scans");
  p.add("marker_period", &O::marker_period).positive().unit("s");
  p.add("save_period", &O::save_period).positive().unit("s");
  p.add("bt_path", &O::bt_path);
  p.add("base_frame", &O::base_frame);
  return p;
}

}  // namespace rescue_mapping
