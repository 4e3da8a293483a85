// Runs a scenario as fast as the machine allows and writes every output into a bag, without a ROS master.
// Same scenario and seed -> byte-identical bag.
//   record_scenario --scenario FILE.yaml --output OUT.bag [--duration S] [--seed N] [--no-images] [--truth-tf]
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include <rosbag/bag.h>

#include "rescue_sim/ros_bridge.h"

namespace {

struct BagWriter {
  rosbag::Bag* bag;
  template <class M>
  void write(const std::string& topic, const M& msg, const ros::Time& t) {
    bag->write(topic, t, msg);
  }
};

int usage() {
  std::cerr << "usage: record_scenario --scenario FILE.yaml --output OUT.bag [--duration S] [--seed N] [--no-images] "
               "[--truth-tf]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, output;
  double duration = -1.0;
  long long seed = -1;
  bool images = true, truth_tf = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        usage();
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--scenario")
      scenario_path = next();
    else if (a == "--output")
      output = next();
    else if (a == "--duration")
      duration = std::atof(next().c_str());
    else if (a == "--seed")
      seed = std::atoll(next().c_str());
    else if (a == "--no-images")
      images = false;
    else if (a == "--truth-tf")
      truth_tf = true;
    else
      return usage();
  }
  if (scenario_path.empty() || output.empty()) return usage();
  try {
    ros::Time::init();
    rescue_sim::Scenario sc = rescue_sim::loadScenario(scenario_path);
    if (duration > 0) sc.duration = duration;
    if (seed >= 0) sc.seed = static_cast<uint64_t>(seed);
    rescue_sim::applyDescriptions(&sc, false);  // no master: rescue_description's nominal URDFs
    const rescue_sim::OccupancyMap map = rescue_sim::OccupancyMap::loadYaml(sc.map_yaml);
    rescue_sim::Simulator sim(sc, map);
    rosbag::Bag bag(output, rosbag::bagmode::Write);
    BagWriter w{&bag};
    const ros::Time t0 = rescue_sim::toRosTime(sim.time());
    tf2_msgs::TFMessage statics;
    for (const auto& t : rescue_sim::sensorMounts(sim)) statics.transforms.push_back(t);
    for (const auto& t : rescue_sim::startTransforms(sim)) statics.transforms.push_back(t);
    bag.write("/tf_static", t0, statics);
    bag.write("/sim/map", t0, rescue_sim::toMsg(map, sim.time()));
    rescue_sim::BridgeSink<BagWriter> sink(w, sim, images, truth_tf, images);
    size_t tags_seen = sim.tags().size();
    while (!sim.finished()) {
      sim.step(sink);
      if (sim.tags().size() != tags_seen) {  // markers change only when a tag is dropped
        tags_seen = sim.tags().size();
        bag.write("/sim/markers", rescue_sim::toRosTime(sim.time()), rescue_sim::worldMarkers(sim));
      }
    }
    bag.write("/sim/markers", rescue_sim::toRosTime(sim.time()), rescue_sim::worldMarkers(sim));
    bag.close();
    std::printf("record_scenario: %s, %.1f s of sim time, %zu agents, %zu tags -> %s\n", sc.name.c_str(), sim.elapsed(),
                sim.agentCount(), sim.tags().size(), output.c_str());
  } catch (const std::exception& e) {
    std::cerr << "record_scenario: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
