#include "rescue_explore/node_options.h"

#include <cmath>

namespace rescue_explore {

rescue_common::ParameterSet<LocalExplorerNodeOptions> localExplorerParameters() {
  using O = LocalExplorerNodeOptions;
  rescue_common::ParameterSet<O> p("local_explorer");
  auto e = [](auto member) {
    return [member](O & o) -> auto& { return o.explorer.*member; };
  };
  auto path = [](auto member) {
    return [member](O & o) -> auto& { return o.explorer.path.*member; };
  };
  auto frontier = [](auto member) {
    return [member](O & o) -> auto& { return o.explorer.frontier.*member; };
  };
  auto utility = [](auto member) {
    return [member](O & o) -> auto& { return o.explorer.utility.*member; };
  };
  auto follow = [](auto member) {
    return [member](O & o) -> auto& { return o.explorer.follow.*member; };
  };
  auto memory = [](auto member) {
    return [member](O & o) -> auto& { return o.explorer.memory.*member; };
  };
  auto deploy = [](auto member) {
    return [member](O & o) -> auto& { return o.explorer.deploy.*member; };
  };
  using L = LocalExplorerOptions;
  using G = GridPathOptions;
  using F = FrontierOptions;
  using U = UtilityOptions;
  using P = PathFollowerOptions;
  using M = PoseMemoryOptions;
  using D = DeploymentOptions;
  // Local navigation (eq 6.1, SPEC 5.1).
  p.add<double>("occ_block", path(&G::occ_block)).probability();
  p.add<double>("alpha_occ", path(&G::alpha_occ)).min(0.0);
  p.add<double>("unknown_occupancy", path(&G::unknown_occupancy)).probability();
  p.add<double>("teammate_cost", path(&G::teammate_cost)).min(0.0).unit("m per step");
  p.add<double>("teammate_radius", path(&G::teammate_radius)).min(0.0).unit("m");
  p.add<int>("max_expansions", path(&G::max_expansions)).range(100, 10000000).unit("cells");
  // Frontiers and utility (eqs 6.2-6.4, SPEC 5.2).
  p.add<double>("free_threshold", frontier(&F::free_threshold)).probability();
  p.add<int>("min_cluster_cells", frontier(&F::min_cluster_cells)).range(1, 100000).unit("cells");
  p.add<int>("max_cluster_cells", frontier(&F::max_cluster_cells)).range(1, 100000).unit("cells");
  p.add<bool>("border_is_frontier", frontier(&F::border_is_frontier));
  p.add<double>("gamma1", utility(&U::gamma1)).min(0.0);
  p.add<double>("gamma2", utility(&U::gamma2)).min(0.0);
  p.add<double>("min_distance", utility(&U::min_distance)).positive().unit("m");
  // Path following.
  p.add<double>("max_speed", follow(&P::max_speed)).positive().unit("m/s");
  p.add<double>("max_turn_rate", follow(&P::max_turn_rate)).positive().unit("rad/s");
  p.add<double>("lookahead", follow(&P::lookahead)).positive().unit("m");
  p.add<double>("turn_in_place", follow(&P::turn_in_place)).range(0.0, M_PI).unit("rad");
  p.add<double>("goal_tolerance", follow(&P::goal_tolerance)).positive().unit("m");
  p.add<double>("blocked_occupancy", follow(&P::blocked_occupancy)).probability();
  p.add<double>("check_distance", follow(&P::check_distance)).min(0.0).unit("m");
  p.add<double>("stuck_time", follow(&P::stuck_time)).positive().unit("s");
  p.add<double>("stuck_progress", follow(&P::stuck_progress)).min(0.0).unit("m");
  p.add<double>("backout_time", follow(&P::backout_time)).min(0.0).unit("s");
  p.add<double>("backout_speed", follow(&P::backout_speed)).min(0.0).unit("m/s");
  // Pose memory on tags (SPEC 5.2 step 4).
  p.add<double>("memory_resolution", memory(&M::resolution)).range(0.01, 2.55).unit("m");
  p.add<double>("memory_radius", memory(&M::radius)).positive().unit("m");
  // Deployment (SPEC 5.3).
  p.add<double>("tag_spacing", deploy(&D::tag_spacing)).positive().unit("m");
  p.add<double>("narrow_width", deploy(&D::narrow_width)).min(0.0).unit("m");
  p.add<double>("narrow_spacing", deploy(&D::narrow_spacing)).min(0.0).unit("m");
  p.add<double>("width_occupied_threshold", deploy(&D::occupied_threshold)).probability();
  p.add<double>("width_max_probe", deploy(&D::max_probe)).positive().unit("m");
  // The explorer.
  p.add<double>("target_period", e(&L::target_period)).positive().unit("s");
  p.add<double>("commitment", e(&L::commitment)).min(0.0);
  p.add<double>("replan_period", e(&L::replan_period)).positive().unit("s");
  p.add<double>("trail_spacing", e(&L::trail_spacing)).positive().unit("m");
  p.add<double>("trail_seen_radius", e(&L::trail_seen_radius)).min(0.0).unit("m");
  p.add<double>("trail_recent", e(&L::trail_recent)).min(0.0).unit("m");
  p.add<double>("done_after", e(&L::done_after)).positive().unit("s");
  p.add<double>("home_tolerance", e(&L::home_tolerance)).positive().unit("m");
  p.add<double>("revisit_distance", e(&L::revisit_distance)).min(0.0).unit("m");
  p.add<double>("odom_heading", e(&L::odom_heading)).unit("rad");
  p.add<double>("deploy_period", e(&L::deploy_period)).positive().unit("s");
  p.add<double>("give_way_distance", e(&L::give_way_distance)).min(0.0).unit("m");
  p.add<double>("global_goal_tolerance", e(&L::global_goal_tolerance)).min(0.0).unit("m");
  p.add<double>("priority_shuffle_time", e(&L::priority_shuffle_time)).positive().unit("s");
  p.add<double>("precedence_time", e(&L::precedence_time)).min(0.0).unit("s");
  p.add<double>("safety_distance", e(&L::safety_distance)).min(0.0).unit("m");
  // The node.
  p.add("control_period", &O::control_period).positive().unit("s");
  p.add("marker_period", &O::marker_period).positive().unit("s");
  p.add("odom_frame", &O::odom_frame);
  p.add("base_frame", &O::base_frame);
  p.add("team_file", &O::team_file).optional();
  p.add("tag_memory", &O::tag_memory);
  p.add("deploy", &O::deploy);
  p.add("deploy_verify_time", &O::deploy_verify_time).positive().unit("s");
  p.add("max_pose_age", &O::max_pose_age).positive().unit("s");
  p.add("goto_fail_time", &O::goto_fail_time).positive().unit("s");
  p.add("operator_yield_time", &O::operator_yield_time).min(0.0).unit("s");
  p.add("frontier_radius", &O::frontier_radius).positive().unit("m");
  p.add("frontier_report_distance", &O::frontier_report_distance).positive().unit("m");
  p.add("teammate_timeout", &O::teammate_timeout).positive().unit("s");
  p.add("drive", &O::drive).oneOf({"cmd_vel", "lurker_cmd"});
  p.add("spin_rate", &O::spin_rate).positive().unit("rad/s");
  return p;
}

rescue_common::ParameterSet<TopoMapNodeOptions> topoMapParameters() {
  using O = TopoMapNodeOptions;
  using R = RobotTopoMapOptions;
  rescue_common::ParameterSet<O> p("topo_map");
  p.add("sigma_base", &O::map, &R::sigma_base).positive().unit("m");
  p.add("sigma_per_sqrt_m", &O::map, &R::sigma_per_sqrt_m).min(0.0).unit("m/sqrt(m)");
  p.add("odom_heading", &O::map, &R::odom_heading).unit("rad");
  p.add("publish_period", &O::publish_period).positive().unit("s");
  p.add("teammates", &O::teammates);
  p.add("radio_links_topic", &O::radio_links_topic);
  p.add("odom_frame", &O::odom_frame);
  p.add("base_frame", &O::base_frame);
  p.add("team_file", &O::team_file).optional();
  return p;
}

rescue_common::ParameterSet<MonitoringAgentNodeOptions> monitoringAgentParameters() {
  using O = MonitoringAgentNodeOptions;
  rescue_common::ParameterSet<O> p("monitoring_agent");
  auto m = [](auto member) {
    return [member](O & o) -> auto& { return o.monitor.*member; };
  };
  auto planner = [](auto member) {
    return [member](O & o) -> auto& { return o.monitor.planner.*member; };
  };
  using M = MonitoringOptions;
  using P = PlannerOptions;
  p.add("solver", &O::solver).oneOf({"greedy", "assignment_ga", "sequential_ga"});
  p.add<double>("ga_time_limit", planner(&P::time_limit_s)).positive().unit("s");
  p.add<int>("ga_population", planner(&P::population)).min(2);
  p.add<bool>("detect_swaps", planner(&P::detect_swaps));
  p.add<double>("period", m(&M::period)).positive().unit("s");
  p.add<int>("hop_threshold", m(&M::hop_threshold)).min(0).unit("hops");
  p.add<double>("lost_timeout", m(&M::lost_timeout)).positive().unit("s");
  p.add<double>("step_timeout", m(&M::step_timeout)).positive().unit("s");
  p.add<double>("default_length", m(&M::default_length)).positive().unit("m");
  p.add("robots", &O::robots);
  p.add("update_period", &O::update_period).positive().unit("s");
  p.add("radio_links_topic", &O::radio_links_topic);
  return p;
}

}  // namespace rescue_explore
