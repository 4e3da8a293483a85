#include "rescue_sim/node_options.h"

namespace rescue_sim {

rescue_common::ParameterSet<SimulatorNodeOptions> simulatorParameters() {
  using O = SimulatorNodeOptions;
  rescue_common::ParameterSet<O> p("simulator");
  p.add("scenario", &O::scenario);
  p.add("realtime_factor", &O::realtime_factor).min(0.0).unit("sim s per wall s");
  p.add("publish_images", &O::publish_images);
  p.add("publish_side_images", &O::publish_side_images);
  p.add("publish_truth_tf", &O::publish_truth_tf);
  p.add("publish_start_transforms", &O::publish_start_transforms);
  p.add("shutdown_when_finished", &O::shutdown_when_finished);
  p.add("start_delay", &O::start_delay).min(0.0).unit("s");
  p.add("markers_period", &O::markers_period).positive().unit("s");
  p.add("seed", &O::seed).min(-1);
  p.add("duration", &O::duration).unit("s");
  p.add("truth_odom_agents", &O::truth_odom_agents);
  p.add("device_agents", &O::device_agents);
  p.add("pace", &O::pace);
  p.add("pace_max_lead", &O::pace_max_lead).min(0.0).unit("s");
  p.add("pace_timeout", &O::pace_timeout).positive().unit("s");
  p.add("first_wait", &O::first_wait).min(0.0).unit("s");
  p.add("wait_for", &O::wait_for);
  p.add("wait_for_subscribers", &O::wait_for_subscribers);
  return p;
}

}  // namespace rescue_sim
