// Measures the simulator's real-time factor on a scenario: the core alone, and with every output converted to a ROS
// message and serialised (what the nodelet does before handing messages to roscpp).
//   sim_speed --scenario FILE.yaml [--duration S] [--images]
// Prints a table and, as its last line, JSON with realtime_factor (with serialisation) and core_realtime_factor.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include <ros/serialization.h>

#include "rescue_sim/ros_bridge.h"

namespace {

struct SerialisingWriter {
  size_t bytes = 0, messages = 0;
  std::vector<uint8_t> buffer;
  template <class M>
  void write(const std::string&, const M& msg, const ros::Time&) {
    const uint32_t n = ros::serialization::serializationLength(msg);
    if (buffer.size() < n) buffer.resize(n);
    ros::serialization::OStream s(buffer.data(), n);
    ros::serialization::serialize(s, msg);
    bytes += n;
    ++messages;
  }
};

double run(const rescue_sim::Scenario& sc, const rescue_sim::OccupancyMap& map, bool bridge, bool images,
           SerialisingWriter* w) {
  rescue_sim::Simulator sim(sc, map);
  struct NullSink : rescue_sim::SimSink {
    bool images;
    bool wantsImages() const override { return images; }
  } null_sink;
  null_sink.images = images;
  rescue_sim::BridgeSink<SerialisingWriter> sink(*w, sim, images, true);
  const auto t0 = std::chrono::steady_clock::now();
  while (!sim.finished()) sim.step(bridge ? static_cast<rescue_sim::SimSink&>(sink) : null_sink);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sim.elapsed() / wall;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  double duration = -1;
  bool images = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--scenario" && i + 1 < argc) path = argv[++i];
    else if (a == "--duration" && i + 1 < argc) duration = std::atof(argv[++i]);
    else if (a == "--images") images = true;
    else { std::cerr << "usage: sim_speed --scenario FILE.yaml [--duration S] [--images]\n"; return 2; }
  }
  if (path.empty()) { std::cerr << "usage: sim_speed --scenario FILE.yaml [--duration S] [--images]\n"; return 2; }
  try {
    rescue_sim::Scenario sc = rescue_sim::loadScenario(path);
    if (duration > 0) sc.duration = duration;
    const rescue_sim::OccupancyMap map = rescue_sim::OccupancyMap::loadYaml(sc.map_yaml);
    SerialisingWriter w;
    const double core = run(sc, map, false, images, &w);
    const double full = run(sc, map, true, images, &w);
    size_t lasers = 0;
    for (const auto& a : sc.agents) lasers += a.lasers.size();
    std::printf("scenario            %s\n", sc.name.c_str());
    std::printf("agents / lasers     %zu / %zu\n", sc.agents.size(), lasers);
    std::printf("sim time            %.1f s\n", sc.duration);
    std::printf("core only           %.1f x real time\n", core);
    std::printf("with messages       %.1f x real time (%zu messages, %.1f MB serialised%s)\n", full, w.messages,
                w.bytes / 1e6, images ? ", images included" : ", images off");
    std::printf("{\"scenario\": \"%s\", \"agents\": %zu, \"lasers\": %zu, \"sim_seconds\": %.1f, \"images\": %s, "
                "\"core_realtime_factor\": %.2f, \"realtime_factor\": %.2f}\n",
                sc.name.c_str(), sc.agents.size(), lasers, sc.duration, images ? "true" : "false", core, full);
  } catch (const std::exception& e) {
    std::cerr << "sim_speed: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
