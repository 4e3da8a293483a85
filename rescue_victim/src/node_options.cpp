#include "rescue_victim/node_options.h"

namespace rescue_victim {

rescue_common::ParameterSet<EvidenceExtractorNodeOptions> evidenceExtractorParameters() {
  using O = EvidenceExtractorNodeOptions;
  rescue_common::ParameterSet<O> p("evidence_extractor");
  auto x = [](auto member) {
    return [member](O & o) -> auto& { return o.extractor.*member; };
  };
  auto skin = [](auto member) {
    return [member](O & o) -> auto& { return o.extractor.skin.*member; };
  };
  auto motion = [](auto member) {
    return [member](O & o) -> auto& { return o.extractor.motion.*member; };
  };
  auto face = [](auto member) {
    return [member](O & o) -> auto& { return o.extractor.face.*member; };
  };
  using E = ExtractorOptions;
  using Y = YuvClass;
  using M = MotionOptions;
  using F = FaceOptions;
  p.add<int>("skin_y_min", skin(&Y::y_min)).range(0, 255);
  p.add<int>("skin_y_max", skin(&Y::y_max)).range(0, 255);
  p.add<int>("skin_u_min", skin(&Y::u_min)).range(0, 255);
  p.add<int>("skin_u_max", skin(&Y::u_max)).range(0, 255);
  p.add<int>("skin_v_min", skin(&Y::v_min)).range(0, 255);
  p.add<int>("skin_v_max", skin(&Y::v_max)).range(0, 255);
  p.add<int>("heat_min", x(&E::heat_min)).range(0, 255).unit("thermal grey level");
  p.add<int>("heat_max", x(&E::heat_max)).range(0, 255).unit("thermal grey level");
  p.add<int>("min_blob_pixels", x(&E::min_blob_pixels)).range(1, 1000000).unit("px");
  p.add<int>("min_thermal_blob_pixels", x(&E::min_thermal_blob_pixels)).range(1, 1000000).unit("px");
  p.add<double>("uniform_thermal_stddev", x(&E::uniform_thermal_stddev)).min(0.0).unit("grey levels");
  p.add<bool>("faces_on_thermal", x(&E::faces_on_thermal));
  p.add<double>("motion_beta", motion(&M::beta)).range(0.0, 1.0);
  p.add<double>("motion_threshold", motion(&M::threshold)).range(0.0, 255.0).unit("grey levels");
  p.add<int>("motion_settle_frames", motion(&M::settle_frames)).range(0, 1000).unit("frames");
  p.add<std::string>("face_cascade", face(&F::cascade));
  p.add<double>("face_scale_factor", face(&F::scale_factor)).above(1.0);
  p.add<int>("face_min_neighbors", face(&F::min_neighbors)).range(0, 100);
  p.add<int>("face_min_size", face(&F::min_size)).range(1, 10000).unit("px");
  p.add<std::vector<double>>("face_rotations", &O::face_rotations).unit("deg");
  p.add<int>("face_rotations_per_frame", face(&F::rotations_per_frame)).range(0, 3).unit("rotations");
  p.add<double>("moving_speed", &O::moving_speed).min(0.0).unit("m/s");
  p.add<double>("moving_turn_rate", &O::moving_turn_rate).min(0.0).unit("rad/s");
  p.add<double>("max_pair_age", &O::max_pair_age).positive().unit("s");
  p.add<double>("max_scan_age", &O::max_scan_age).positive().unit("s");
  p.add<std::string>("odom_topic", &O::odom_topic);
  p.add<std::string>("odom_frame", &O::odom_frame);
  p.add<std::string>("base_frame", &O::base_frame);
  return p;
}

rescue_common::ParameterSet<VictimDetectorNodeOptions> victimDetectorParameters() {
  using O = VictimDetectorNodeOptions;
  rescue_common::ParameterSet<O> p("victim_detector");
  p.add<std::string>("model_file", &O::model_file);
  p.add<std::string>("solver", &O::solver).oneOf({"mincut", "lp"});
  p.add<double>("min_confidence", &O::min_confidence).probability();
  p.add<double>("cluster_distance", &O::cluster_distance).positive().unit("m");
  p.add<int>("min_cluster_frames", &O::min_cluster_frames).range(1, 1000).unit("frames");
  p.add<double>("track_distance", &O::track_distance).positive().unit("m");
  p.add<double>("report_period", &O::report_period).min(0.0).unit("s");
  p.add<int>("crop_margin", &O::crop_margin).range(0, 1000).unit("px");
  p.add<std::string>("odom_frame", &O::odom_frame);
  p.add<std::string>("base_frame", &O::base_frame);
  return p;
}

rescue_common::ParameterSet<VictimRegistryNodeOptions> victimRegistryParameters() {
  using O = VictimRegistryNodeOptions;
  rescue_common::ParameterSet<O> p("victim_registry");
  p.add<double>("merge_distance", [](O& o) -> double& { return o.registry.merge_distance; }).positive().unit("m");
  p.add<std::vector<std::string>>("agents", &O::agents);
  p.add<std::string>("database", &O::database);
  p.add<std::string>("agent_topic_prefix", &O::agent_topic_prefix).optional();
  p.add<std::string>("graph_topic", &O::graph_topic);
  p.add<std::string>("corrected_path_topic", &O::corrected_path_topic);
  p.add<double>("trajectory_tolerance", [](O& o) -> double& { return o.registry.trajectory_tolerance; })
      .min(0.0)
      .unit("s");
  p.add<std::string>("map_frame", &O::map_frame);
  p.add<double>("publish_period", &O::publish_period).positive().unit("s");
  p.add<std::string>("team_file", &O::team_file);
  return p;
}

}  // namespace rescue_victim
