#include "rescue_slam/node_options.h"

namespace rescue_slam {

namespace {
// The three noise keys that every tracker of increments shares.
template <class O>
void addNoise(rescue_common::ParameterSet<O>& p, MotionNoiseOptions O::*noise) {
  p.add("sigma_d", noise, &MotionNoiseOptions::sigma_d).min(0.0).unit("m/sqrt(m)");
  p.add("sigma_alpha", noise, &MotionNoiseOptions::sigma_alpha).min(0.0).unit("rad/sqrt(rad)");
  p.add("sigma_alpha_floor", noise, &MotionNoiseOptions::sigma_alpha_floor).min(0.0).unit("rad");
}
}  // namespace

rescue_common::ParameterSet<DeadReckoningNodeOptions> deadReckoningParameters() {
  using O = DeadReckoningNodeOptions;
  rescue_common::ParameterSet<O> p("dead_reckoning");
  addNoise(p, &O::noise);
  p.add("odom_frame", &O::odom_frame);
  p.add("base_frame", &O::base_frame);
  p.add("publish_tf", &O::publish_tf);
  return p;
}

rescue_common::ParameterSet<OdometryIncrementsNodeOptions> odometryIncrementsParameters() {
  using O = OdometryIncrementsNodeOptions;
  using I = OdometryIncrementOptions;
  rescue_common::ParameterSet<O> p("odometry_increments");
  p.add("max_step", &O::increments, &I::max_step).positive().unit("m");
  p.add("max_turn", &O::increments, &I::max_turn).positive().unit("rad");
  p.add("max_gap", &O::increments, &I::max_gap).positive().unit("s");
  p.add("base_frame", &O::base_frame);
  p.add("odometry_timeout", &O::odometry_timeout).positive().unit("s");
  return p;
}

rescue_common::ParameterSet<SensorRelayNodeOptions> sensorRelayParameters() {
  using O = SensorRelayNodeOptions;
  rescue_common::ParameterSet<O> p("sensor_relay");
  p.add("imu", &O::imu);
  p.add("rfid", &O::rfid);
  p.add("default_frame_scan", &O::default_frame_scan);
  p.add("default_frame_imu", &O::default_frame_imu);
  p.add("default_frame_rfid", &O::default_frame_rfid);
  return p;
}

namespace {
// The heading filter's keys, the same in every nodelet that has one.
template <class O>
void addHeadingParameters(rescue_common::ParameterSet<O>& p) {
  p.add("heading_filter", &O::heading_filter);
  p.template add<double>("compass_sigma_deg", [](O& o) -> double& { return o.heading.compass_sigma; })
      .positive()
      .scale(M_PI / 180.0)
      .unit("deg");
  p.template add<double>("gyro_noise_density", [](O& o) -> double& { return o.heading.gyro_noise_density; })
      .min(0.0)
      .unit("rad/sqrt(s)");
  p.template add<double>("gyro_bias_random_walk", [](O& o) -> double& { return o.heading.gyro_bias_random_walk; })
      .min(0.0)
      .unit("rad/s/sqrt(s)");
  p.template add<double>("heading_gate_sigmas", [](O& o) -> double& { return o.heading.gate_sigmas; }).positive();
  p.template add<double>("min_magnetic_disturbance", [](O& o) -> double& { return o.heading.min_disturbance; })
      .min(0.0)
      .unit("s");
  p.template add<double>("max_magnetic_disturbance", [](O& o) -> double& { return o.heading.max_disturbance; })
      .positive()
      .unit("s");
}
}  // namespace

rescue_common::ParameterSet<WheelOdometryNodeOptions> wheelOdometryParameters() {
  using O = WheelOdometryNodeOptions;
  using W = WheelOdometryOptions;
  rescue_common::ParameterSet<O> p("wheel_odometry");
  p.add("wheel_base", &O::odometry, &W::wheel_base).positive().unit("m");
  p.add("imu_timeout", &O::odometry, &W::imu_timeout).positive().unit("s");
  p.add("max_wheel_speed", &O::odometry, &W::max_wheel_speed).positive().unit("m/s");
  p.add("wheel_rotation_variance_factor", &O::odometry, &W::wheel_rotation_variance_factor).positive();
  p.add<double>("sigma_d", [](O& o) -> double& { return o.odometry.noise.sigma_d; }).min(0.0).unit("m/sqrt(m)");
  p.add<double>("sigma_alpha", [](O& o) -> double& { return o.odometry.noise.sigma_alpha; })
      .min(0.0)
      .unit("rad/sqrt(rad)");
  p.add<double>("sigma_alpha_floor", [](O& o) -> double& { return o.odometry.noise.sigma_alpha_floor; })
      .min(0.0)
      .unit("rad");
  p.add("sigma_d_slip", &O::odometry, &W::sigma_d_slip).min(0.0).unit("m/sqrt(m)");
  p.add("slip_model", &O::slip_model).optional();
  p.add("slip_speed_window", &O::slip, &SlipClassifierOptions::speed_window).min(1).unit("samples");
  p.add("slip_vote_window", &O::slip, &SlipClassifierOptions::vote_window).min(1).unit("samples");
  p.add("slip_vote_needed", &O::slip, &SlipClassifierOptions::vote_needed).min(1).unit("samples");
  addHeadingParameters(p);
  return p;
}

rescue_common::ParameterSet<PdrNodeOptions> pdrParameters() {
  using O = PdrNodeOptions;
  rescue_common::ParameterSet<O> p("pdr");
  p.add("step_length", &O::pdr, &PdrOptions::step_length).positive().unit("m");
  p.add("sigma_d2_per_m", &O::pdr, &PdrOptions::sigma_d2_per_m).min(0.0).unit("m^2/m");
  p.add("sigma_theta_deg", &O::pdr, &PdrOptions::sigma_theta).range(0.0, 180.0).scale(M_PI / 180.0).unit("deg");
  p.add<double>("sample_rate", [](O& o) -> double& { return o.pdr.steps.sample_rate; }).positive().unit("Hz");
  p.add<double>("cutoff", [](O& o) -> double& { return o.pdr.steps.cutoff; }).positive().unit("Hz");
  p.add<double>("min_step_interval", [](O& o) -> double& { return o.pdr.steps.min_step_interval; }).min(0.0).unit("s");
  p.add<double>("threshold_factor", [](O& o) -> double& { return o.pdr.steps.threshold_factor; }).min(0.0);
  p.add<double>("min_peak", [](O& o) -> double& { return o.pdr.steps.min_peak; }).min(0.0).unit("m/s^2");
  p.add<double>("window", [](O& o) -> double& { return o.pdr.steps.window; }).positive().unit("s");
  p.add<double>("standing_variance", [](O& o) -> double& { return o.pdr.steps.standing_variance; })
      .min(0.0)
      .unit("(m/s^2)^2");
  p.add("imu_timeout", &O::imu_timeout).positive().unit("s");
  addHeadingParameters(p);
  return p;
}

rescue_common::ParameterSet<ScanMatcherNodeOptions> scanMatcherParameters() {
  using O = ScanMatcherNodeOptions;
  using M = ScanMatcherOptions;
  rescue_common::ParameterSet<O> p("scan_matcher");
  p.add("local_map_scans", &O::matcher, &M::local_map_scans).min(1).unit("scans");
  p.add("keyframe_distance", &O::matcher, &M::keyframe_distance).min(0.0).unit("m");
  p.add("keyframe_angle", &O::matcher, &M::keyframe_angle).min(0.0).unit("rad");
  p.add("revisit_radius", &O::matcher, &M::revisit_radius).min(0.0).unit("m");
  p.add("revisit_keyframes", &O::matcher, &M::revisit_keyframes).min(0).unit("keyframes");
  p.add("archive_spacing", &O::matcher, &M::archive_spacing).positive().unit("m");
  p.add("cell_size", &O::matcher, &M::cell_size).positive().unit("m");
  p.add("hit_sigma", &O::matcher, &M::hit_sigma).positive().unit("m");
  p.add("coarse_cell_size", &O::matcher, &M::coarse_cell_size).positive().unit("m");
  p.add("coarse_hit_sigma", &O::matcher, &M::coarse_hit_sigma).positive().unit("m");
  p.add("max_usable_range", &O::matcher, &M::max_usable_range).positive().unit("m");
  p.add("point_spacing", &O::matcher, &M::point_spacing).min(0.0).unit("m");
  p.add("join_distance", &O::matcher, &M::join_distance).min(0.0).unit("m");
  p.add("search_xy", &O::matcher, &M::search_xy).min(0.0).unit("m");
  p.add("search_theta", &O::matcher, &M::search_theta).range(0.0, M_PI).unit("rad");
  p.add("search_step_theta", &O::matcher, &M::search_step_theta).positive().unit("rad");
  p.add("search_theta_per_turn", &O::matcher, &M::search_theta_per_turn).min(0.0).unit("rad/rad");
  p.add("max_far_fraction", &O::matcher, &M::max_far_fraction).probability();
  p.add("min_points", &O::matcher, &M::min_points).min(1).unit("points");
  p.add("min_score", &O::matcher, &M::min_score).probability();
  p.add("match_sigma_xy_floor", &O::matcher, &M::match_sigma_xy_floor).positive().unit("m");
  p.add("match_sigma_theta_floor", &O::matcher, &M::match_sigma_theta_floor).positive().unit("rad");
  p.add("match_covariance_scale", &O::matcher, &M::match_covariance_scale).positive();
  p.add("residual_correlation_length", &O::matcher, &M::residual_correlation_length).min(0.0).unit("m");
  addNoise(p, &O::noise);
  p.add("odom_frame", &O::odom_frame);
  p.add("base_frame", &O::base_frame);
  p.add("publish_tf", &O::publish_tf);
  p.add("laser_tf_timeout", &O::laser_tf_timeout).min(0.0).unit("s");
  p.add("max_odometry_wait", &O::max_odometry_wait).min(0.0).unit("s");
  p.add("absolute_heading", &O::absolute_heading);
  p.add("absolute_heading_gate_sigmas", &O::matcher, &M::absolute_heading_gate_sigmas).positive();
  p.add("imu_timeout", &O::imu_timeout).positive().unit("s");
  addHeadingParameters(p);
  return p;
}

rescue_common::ParameterSet<VisualOdometryNodeOptions> visualOdometryParameters() {
  using O = VisualOdometryNodeOptions;
  using V = VisualOdometryOptions;
  rescue_common::ParameterSet<O> p("visual_odometry");
  p.add("translational_speed", &O::translational_speed).positive().unit("m/s");
  p.add("max_features", &O::vo, &V::max_features).min(1).unit("corners");
  p.add("min_features", &O::vo, &V::min_features).min(0).unit("corners");
  p.add("feature_quality", &O::vo, &V::feature_quality).range(0.0, 1.0);
  p.add("feature_min_distance", &O::vo, &V::feature_min_distance).min(0.0).unit("px");
  p.add("lk_window", &O::vo, &V::lk_window).min(3).unit("px");
  p.add("lk_levels", &O::vo, &V::lk_levels).range(0, 8);
  p.add("max_track_frames", &O::vo, &V::max_track_frames).min(1).unit("frames");
  p.add("rotation_filter", &O::vo, &V::rotation_filter);
  p.add<int>("rotation_samples", [](O& o) -> int& { return o.vo.rotation.samples; }).min(1).unit("pairs");
  p.add<int>("rotation_min_centres", [](O& o) -> int& { return o.vo.rotation.min_centres; }).min(1).unit("centres");
  p.add("sigma_d", &O::vo, &V::sigma_d).min(0.0).unit("m/sqrt(m)");
  p.add<double>("sigma_alpha", [](O& o) -> double& { return o.vo.noise.sigma_alpha; }).min(0.0).unit("rad/sqrt(rad)");
  p.add<double>("sigma_alpha_floor", [](O& o) -> double& { return o.vo.noise.sigma_alpha_floor; }).min(0.0).unit("rad");
  p.add("imu_timeout", &O::imu_timeout).positive().unit("s");
  p.add("model", &O::model).optional();
  addHeadingParameters(p);
  return p;
}

rescue_common::ParameterSet<RfidEdgeEstimatorNodeOptions> rfidEdgeEstimatorParameters() {
  using O = RfidEdgeEstimatorNodeOptions;
  rescue_common::ParameterSet<O> p("rfid_edge_estimator");
  p.add("rearm_distance", &O::estimator, &RfidEdgeEstimatorOptions::rearm_distance).min(0.0).unit("m");
  p.add("max_read_wait", &O::estimator, &RfidEdgeEstimatorOptions::max_read_wait).min(0.0).unit("s");
  addNoise(p, &O::noise);
  return p;
}

rescue_common::ParameterSet<RfidSlamStationNodeOptions> rfidSlamStationParameters() {
  using O = RfidSlamStationNodeOptions;
  using G = RfidSlamGraphOptions;
  rescue_common::ParameterSet<O> p("rfid_slam_station");
  p.add("detection_radius_robot", &O::graph, &G::detection_radius_robot).positive().unit("m");
  p.add("detection_radius_human", &O::graph, &G::detection_radius_human).positive().unit("m");
  p.add("loop_sigma_scale", &O::graph, &G::loop_sigma_scale).positive();
  p.add("loop_sigma_theta_robot", &O::graph, &G::loop_sigma_theta_robot).positive().unit("rad");
  p.add("loop_sigma_theta_human", &O::graph, &G::loop_sigma_theta_human).positive().unit("rad");
  p.add("linear_initialization", &O::graph, &G::linear_initialization);
  p.add("incremental_max_new_edges", &O::graph, &G::incremental_max_new_edges).min(0).unit("edges");
  p.add("optimizer", &O::optimizer).oneOf({"lm", "gn"});
  p.add("team_file", &O::team_file).optional();
  p.add("map_frame", &O::map_frame);
  p.add("odom_frame", &O::odom_frame);
  p.add("path_period", &O::path_period).positive().unit("s");
  p.add("tf_rate", &O::tf_rate).positive().unit("Hz");
  p.add("publish_tf", &O::publish_tf);
  p.add("agent_topic_prefix", &O::agent_topic_prefix).optional();
  p.add("graph_period", &O::graph_period).positive().unit("s");
  p.add("edge_queue", &O::edge_queue).positive().unit("messages");
  p.add("settle_after", &O::settle_after).min(0.0).unit("s");
  p.add("database", &O::database).optional();
  return p;
}

rescue_common::ParameterSet<DrfidAgentNodeOptions> drfidAgentParameters() {
  using O = DrfidAgentNodeOptions;
  rescue_common::ParameterSet<O> p("drfid_agent");
  // At least the 16-byte header and one 27-byte entry, in whole 4-byte ISO 15693 blocks.
  p.add("tag_memory_bytes", &O::tag_memory_bytes).range(44, 65536).unit("bytes");
  p.add("give_up_after", &O::give_up_after).positive().unit("s");
  p.add("radio_exchange", &O::radio_exchange);
  p.add("exchange_period", &O::exchange_period).positive().unit("s");
  p.add("exchange_topic", &O::exchange_topic);
  p.add("radio_links_topic", &O::radio_links_topic);
  p.add("start_pose", &O::start_pose).size(3).unit("m, m, rad");
  p.add("team_file", &O::team_file).optional();
  p.add("north_aligned", &O::north_aligned);
  p.add("tag_memory", &O::tag_memory);
  p.add("map_frame", &O::map_frame);
  return p;
}

}  // namespace rescue_slam
