// Measures the simulator's real-time factor on a scenario, in three runs: the core without cameras, the core with the
// cameras the stack needs (the Lurker's side camera for its visual odometry; colour and thermal with --images), and
// with every output converted to a ROS message and serialised (what the nodelet does before handing messages to
// roscpp), with the messages and bytes per topic (agent namespaces folded together).
//   sim_speed --scenario FILE.yaml [--duration S] [--images]
// Prints tables and, as its last line, JSON with realtime_factor (with messages), core_realtime_factor (no
// cameras), core_with_cameras_realtime_factor and the per-topic figures.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <ros/serialization.h>

#include "rescue_sim/ros_bridge.h"

namespace {

struct SerialisingWriter {
  size_t bytes = 0, messages = 0;
  std::map<std::string, std::pair<size_t, size_t>> per_topic;  // folded topic -> (messages, bytes)
  std::vector<uint8_t> buffer;
  std::set<std::string> agents;
  template <class M>
  void write(const std::string& topic, const M& msg, const ros::Time&) {
    const uint32_t n = ros::serialization::serializationLength(msg);
    if (buffer.size() < n) buffer.resize(n);
    ros::serialization::OStream s(buffer.data(), n);
    ros::serialization::serialize(s, msg);
    bytes += n;
    ++messages;
    auto& t = per_topic[fold(topic)];
    ++t.first;
    t.second += n;
  }
  // "/zerg1/scan" -> "/<agent>/scan", "/sim/zerg1/ground_truth" -> "/sim/<agent>/ground_truth".
  std::string fold(const std::string& topic) const {
    std::string out = topic;
    for (const auto& a : agents) {
      const std::string key = "/" + a + "/";
      const size_t at = out.find(key);
      if (at != std::string::npos) out.replace(at, key.size(), "/<agent>/");
    }
    return out;
  }
};

// No outputs, only the cameras rendered as the options say.
struct NullSink : rescue_sim::SimSink {
  bool images = false, side = false;
  bool wantsImages() const override { return images; }
  bool wantsSideImages() const override { return side; }
};

double run(const rescue_sim::Scenario& sc, const rescue_sim::OccupancyMap& map, bool bridge, bool cameras, bool images,
           SerialisingWriter* w) {
  rescue_sim::Simulator sim(sc, map);
  NullSink null_sink;
  null_sink.images = cameras && images;
  null_sink.side = cameras;
  for (size_t i = 0; i < sim.agentCount(); ++i) w->agents.insert(sim.agentSpec(i).name);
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
    if (a == "--scenario" && i + 1 < argc)
      path = argv[++i];
    else if (a == "--duration" && i + 1 < argc)
      duration = std::atof(argv[++i]);
    else if (a == "--images")
      images = true;
    else {
      std::cerr << "usage: sim_speed --scenario FILE.yaml [--duration S] [--images]\n";
      return 2;
    }
  }
  if (path.empty()) {
    std::cerr << "usage: sim_speed --scenario FILE.yaml [--duration S] [--images]\n";
    return 2;
  }
  try {
    rescue_sim::Scenario sc = rescue_sim::loadScenario(path);
    if (duration > 0) sc.duration = duration;
    const rescue_sim::OccupancyMap map = rescue_sim::OccupancyMap::loadYaml(sc.map_yaml);
    SerialisingWriter w;
    const double core = run(sc, map, false, false, images, &w);
    const double core_cameras = run(sc, map, false, true, images, &w);
    const double full = run(sc, map, true, true, images, &w);
    size_t lasers = 0;
    for (const auto& a : sc.agents) lasers += a.lasers.size();
    std::printf("scenario            %s\n", sc.name.c_str());
    std::printf("agents / lasers     %zu / %zu\n", sc.agents.size(), lasers);
    std::printf("sim time            %.1f s\n", sc.duration);
    std::printf("core, no cameras    %.1f x real time\n", core);
    std::printf("core with cameras   %.1f x real time (%s)\n", core_cameras,
                images ? "side, colour and thermal" : "the Lurker's side camera; colour and thermal off");
    std::printf("with messages       %.1f x real time (%zu messages, %.1f MB serialised)\n", full, w.messages,
                w.bytes / 1e6);
    std::vector<std::pair<std::string, std::pair<size_t, size_t>>> topics(w.per_topic.begin(), w.per_topic.end());
    std::sort(topics.begin(), topics.end(),
              [](const auto& a, const auto& b) { return a.second.second > b.second.second; });
    std::printf("\n%-34s %10s %10s %7s\n", "topic (all agents)", "messages", "MB", "share");
    std::string json_topics;
    for (const auto& t : topics) {
      std::printf("%-34s %10zu %10.1f %6.1f%%\n", t.first.c_str(), t.second.first, t.second.second / 1e6,
                  100.0 * t.second.second / std::max<size_t>(1, w.bytes));
      json_topics += (json_topics.empty() ? "" : ", ") + std::string("\"") + t.first + "\": [" +
                     std::to_string(t.second.first) + ", " + std::to_string(t.second.second) + "]";
    }
    std::printf(
        "{\"scenario\": \"%s\", \"agents\": %zu, \"lasers\": %zu, \"sim_seconds\": %.1f, \"images\": %s, "
        "\"core_realtime_factor\": %.2f, \"core_with_cameras_realtime_factor\": %.2f, \"realtime_factor\": %.2f, "
        "\"messages\": %zu, \"bytes\": %zu, \"topics\": {%s}}\n",
        sc.name.c_str(), sc.agents.size(), lasers, sc.duration, images ? "true" : "false", core, core_cameras, full,
        w.messages, w.bytes, json_topics.c_str());
  } catch (const std::exception& e) {
    std::cerr << "sim_speed: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
