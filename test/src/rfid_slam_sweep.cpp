// The thesis's simulated RFID-SLAM experiment (Fig. 4.4, SPEC 10.2): for each scenario (maps of about 263, 589 and
// 1240 m^2), the simulator drives the team once (ground truth and every tag read); then, for each odometry noise
// level and seeded run, every agent's odometry is corrupted, its RFID edges estimated (RfidEdgeEstimator), all of them
// joined at the station (RfidSlamGraph) and optimised. Prints one JSON line per scenario and level: mean position
// error of the agents at their tag reads before and after the correction (mean and std over runs), the
// optimisation time, and (thesis Table 4.1) the robots' and the responders' errors after correcting their graph
// alone and the joint graph.
//   rfid_slam_sweep --scenario A.yaml [--scenario B.yaml ...] [--levels 0.02,0.05,0.1,0.2,0.3] [--runs N] [--seed S]
// Noise model at level s: each truth increment (d, alpha) over 20 ms becomes d (1 + e) + N(0, (s/5)^2 |d|) and
// alpha + N(0, s^2 |d|) + b |d|, with a per-run scale error e ~ N(0, (s/5)^2) and heading drift b ~ N(0, (s/2)^2)
// (rad per metre) per agent: s is the heading noise in rad/sqrt(m).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "rescue_sim/map.h"
#include "rescue_sim/scenario.h"
#include "rescue_sim/simulator.h"
#include "rescue_common/se2.h"
#include "rescue_slam/rfid_slam.h"
#include "rescue_slam/rfid_slam_graph.h"

namespace {

struct AgentLog {
  bool human = false;
  std::vector<double> t;
  std::vector<Eigen::Vector3d> pose;  // ground truth at 50 Hz
  std::vector<std::pair<double, std::string>> reads;
};

struct Recorder : rescue_sim::SimSink {
  std::map<std::string, AgentLog>* logs;
  bool wantsImages() const override { return false; }
  bool wantsSideImages() const override { return false; }
  void truth(const rescue_sim::TruthOut& o) override {
    AgentLog& a = (*logs)[o.agent];
    a.t.push_back(o.stamp);
    a.pose.emplace_back(o.truth.pose.x, o.truth.pose.y, o.truth.pose.yaw);
  }
  void rfid(const rescue_sim::RfidOut& o) override { (*logs)[o.agent].reads.emplace_back(o.stamp, o.uid); }
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / v.size();
}
double stdev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return v.empty() ? 0.0 : std::sqrt(s / v.size());
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> scenarios;
  std::vector<double> levels = {0.02, 0.05, 0.1, 0.2, 0.3};
  int runs = 20;
  unsigned seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--scenario")
      scenarios.push_back(v);
    else if (k == "--runs")
      runs = std::atoi(v.c_str());
    else if (k == "--seed")
      seed = static_cast<unsigned>(std::atoi(v.c_str()));
    else if (k == "--levels") {
      levels.clear();
      std::stringstream ss(v);
      std::string x;
      while (std::getline(ss, x, ',')) levels.push_back(std::atof(x.c_str()));
    } else {
      std::cerr << "usage: rfid_slam_sweep --scenario FILE [--scenario ...] [--levels a,b,c] [--runs N] [--seed S]\n";
      return 2;
    }
  }
  if (scenarios.empty()) {
    std::cerr << "rfid_slam_sweep: give at least one --scenario\n";
    return 2;
  }
  for (const std::string& path : scenarios) {
    rescue_sim::Scenario sc;
    try {
      sc = rescue_sim::loadScenario(path);
    } catch (const std::exception& e) {
      std::cerr << "rfid_slam_sweep: " << e.what() << "\n";
      return 1;
    }
    const rescue_sim::OccupancyMap map = rescue_sim::OccupancyMap::loadYaml(sc.map_yaml);
    std::map<std::string, AgentLog> logs;
    {
      rescue_sim::Simulator sim(sc, map);
      Recorder rec;
      rec.logs = &logs;
      while (!sim.finished()) sim.step(rec);
    }
    for (const auto& a : sc.agents) logs[a.name].human = a.type == rescue_sim::AgentSpec::PEDESTRIAN;
    std::set<std::string> uids;
    for (const auto& kv : logs)
      for (const auto& r : kv.second.reads) uids.insert(r.second);
    for (double level : levels) {
      std::vector<double> before, after, secs;
      double online_inc_s = 0.0, online_full_s = 0.0, online_inc_m = 0.0, online_full_m = 0.0;
      size_t online_edges = 0;
      // Thesis Table 4.1 pattern: robots' graph alone, responders' alone, and joint, each scored on its agents.
      std::vector<double> robots_alone, humans_alone, joint_robots, joint_humans;
      for (int run = 0; run < runs; ++run) {
        std::mt19937 rng(seed * 7919u + run * 104729u + static_cast<unsigned>(level * 1e4));
        std::normal_distribution<double> n(0.0, 1.0);
        // Each agent's edges once per run, so that every graph below sees the same noise.
        struct Edge {
          rescue_slam::RfidEdgeEstimate e;
          Eigen::Vector3d truth;
        };
        std::map<std::string, std::vector<Edge>> edges;
        for (auto& kv : logs) {
          const AgentLog& a = kv.second;
          if (a.pose.size() < 2) continue;
          rescue_slam::RfidEdgeEstimatorOptions eo;
          eo.rearm_distance = a.human ? 0.6 : 0.4;
          rescue_slam::RfidEdgeEstimator est(eo);
          est.detection("start/" + kv.first, a.t.front());
          const double scale = (level / 5.0) * n(rng), drift = (level / 2.0) * n(rng);
          size_t r = 0;
          for (size_t k = 1; k < a.pose.size(); ++k) {
            const Eigen::Vector3d inc = rescue_common::relativePose(a.pose[k - 1], a.pose[k]);
            const double d = inc.head<2>().norm() * (inc.x() < 0 ? -1.0 : 1.0);
            const double ad = std::abs(d);
            const double dm = d * (1.0 + scale) + (level / 5.0) * std::sqrt(ad) * n(rng);
            const double am = inc.z() + level * std::sqrt(ad) * n(rng) + drift * ad;
            Eigen::Matrix2d cov =
                Eigen::Vector2d((level / 5.0) * (level / 5.0) * ad + 1e-10, level * level * ad + 1e-10).asDiagonal();
            est.increment(dm, am, cov);
            while (r < a.reads.size() && a.reads[r].first <= a.t[k]) {
              const auto e = est.detection(a.reads[r].second, a.reads[r].first);
              if (e) edges[kv.first].push_back(Edge{*e, a.pose[k]});
              ++r;
            }
          }
        }
        // Builds and optimises the graph of the agents `use` selects; returns the mean error before and after at the
        // reads of the agents `score` selects, and the optimisation time.
        auto solve = [&](auto use, auto score, double* b, double* a, double* s) {
          rescue_slam::RfidSlamGraph graph;
          std::vector<std::pair<int, Eigen::Vector3d>> truth_at;
          for (const auto& kv : edges) {
            const AgentLog& ag = logs.at(kv.first);
            if (!use(ag)) continue;
            graph.addAgent(kv.first, ag.pose.front(), ag.human);
            for (const auto& e : kv.second) {
              const int v = graph.addEdge(kv.first, e.e.to_uid, e.e.t_to, e.e.displacement, e.e.covariance);
              if (v >= 0 && score(ag)) truth_at.emplace_back(v, e.truth);
            }
          }
          if (truth_at.empty()) return false;
          auto err = [&](bool optimised) {
            double sum = 0;
            for (const auto& p : truth_at) {
              const Eigen::Vector3d x = optimised ? graph.pose(p.first) : graph.deadReckonedPose(p.first);
              sum += (x.head<2>() - p.second.head<2>()).norm();
            }
            return sum / truth_at.size();
          };
          if (b) *b = err(false);
          const auto t0 = std::chrono::steady_clock::now();
          graph.optimize();
          if (s) *s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          *a = err(true);
          return true;
        };
        // The station online (first run of each level): edges in the order of their reads, a solve after each, once
        // incrementally (RfidSlamGraphOptions::incremental_max_new_edges) and once with a full solve every time.
        if (before.empty()) {
          std::vector<std::tuple<double, std::string, const Edge*>> order;
          for (const auto& kv : edges)
            for (const auto& e : kv.second) order.emplace_back(e.e.t_to, kv.first, &e);
          std::sort(order.begin(), order.end(),
                    [](const auto& x, const auto& y) { return std::get<0>(x) < std::get<0>(y); });
          for (int incremental = 1; incremental >= 0; --incremental) {
            rescue_slam::RfidSlamGraphOptions go;
            if (!incremental) go.incremental_max_new_edges = 0;
            rescue_slam::RfidSlamGraph graph(go);
            for (const auto& kv : edges)
              graph.addAgent(kv.first, logs.at(kv.first).pose.front(), logs.at(kv.first).human);
            std::vector<std::pair<int, Eigen::Vector3d>> truth_at;
            double total = 0.0;
            for (const auto& o : order) {
              const Edge& e = *std::get<2>(o);
              const int v = graph.addEdge(std::get<1>(o), e.e.to_uid, e.e.t_to, e.e.displacement, e.e.covariance);
              if (v >= 0) truth_at.emplace_back(v, e.truth);
              const auto t0 = std::chrono::steady_clock::now();
              graph.optimize();
              total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            }
            double sum = 0.0;
            for (const auto& p : truth_at) sum += (graph.pose(p.first).head<2>() - p.second.head<2>()).norm();
            (incremental ? online_inc_s : online_full_s) = total;
            (incremental ? online_inc_m : online_full_m) = truth_at.empty() ? 0.0 : sum / truth_at.size();
            online_edges = order.size();
          }
        }
        auto all = [](const AgentLog&) { return true; };
        auto robots = [](const AgentLog& g) { return !g.human; };
        auto humans = [](const AgentLog& g) { return g.human; };
        double b, a, t;
        if (!solve(all, all, &b, &a, &t)) continue;
        before.push_back(b);
        after.push_back(a);
        secs.push_back(t);
        if (solve(robots, robots, nullptr, &a, nullptr)) robots_alone.push_back(a);
        if (solve(humans, humans, nullptr, &a, nullptr)) humans_alone.push_back(a);
        if (solve(all, robots, nullptr, &a, nullptr)) joint_robots.push_back(a);
        if (solve(all, humans, nullptr, &a, nullptr)) joint_humans.push_back(a);
      }
      std::cout << "{\"scenario\": \"" << sc.name << "\", \"level\": " << level << ", \"runs\": " << before.size()
                << ", \"tags\": " << uids.size() << ", \"agents\": " << logs.size()
                << ", \"before_m\": " << mean(before) << ", \"before_std\": " << stdev(before)
                << ", \"after_m\": " << mean(after) << ", \"after_std\": " << stdev(after)
                << ", \"optimise_s\": " << mean(secs) << ", \"robots_alone_m\": " << mean(robots_alone)
                << ", \"robots_joint_m\": " << mean(joint_robots) << ", \"humans_alone_m\": " << mean(humans_alone)
                << ", \"humans_joint_m\": " << mean(joint_humans) << ", \"online_edges\": " << online_edges
                << ", \"online_incremental_s\": " << online_inc_s << ", \"online_full_s\": " << online_full_s
                << ", \"online_incremental_after_m\": " << online_inc_m
                << ", \"online_full_after_m\": " << online_full_m << "}" << std::endl;
    }
  }
  return 0;
}
