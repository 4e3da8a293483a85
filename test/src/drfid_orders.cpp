// The thesis's DRFID-SLAM evaluation (4.5.3, Fig. 4.14): six responders' walks (rescue_sim scenario drfid_six) are
// replayed one after the other in all 720 orders. Each walker reads the tags on its way, writes its edge into each
// tag and copies what it knows (Algorithm 2, rescue_slam::drfidVisit), takes what the tag knows, and at the end
// corrects its own track with the union graph it has collected (tags as vertices, positions in the north-aligned
// frame as PDR with a compass gives them, the entry fixed). Prints, for the i-th walker of an order, the mean error
// at its tag reads before (its own dead reckoning) and after, over all orders; JSON last.
//   drfid_orders --scenario drfid_six.yaml [--seed S] [--memory BYTES]   (0 = unbounded "virtual" tag memory)
// PDR noise per walker (seeded): step-length scale N(0, 0.08), compass bias N(0, 8 deg), per-metre noise 0.05 m.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "rescue_sim/map.h"
#include "rescue_sim/scenario.h"
#include "rescue_sim/simulator.h"
#include "rescue_slam/drfid.h"
#include "rescue_slam/pose_graph.h"

namespace {
struct Read {
  uint32_t tag;
  Eigen::Vector2d truth;  // the walker's true position at the read
};
struct Recorder : rescue_sim::SimSink {
  std::map<std::string, std::vector<Read>> reads;
  const rescue_sim::Simulator* sim = nullptr;
  bool wantsImages() const override { return false; }
  bool wantsSideImages() const override { return false; }
  void rfid(const rescue_sim::RfidOut& o) override {
    auto& v = reads[o.agent];
    const uint32_t t = rescue_slam::drfidKey(o.uid);
    if (!v.empty() && v.back().tag == t) return;
    const auto& p = sim->agentTruth(sim->agentIndex(o.agent)).pose;
    v.push_back(Read{t, Eigen::Vector2d(p.x, p.y)});
  }
};
constexpr uint32_t kEntry = 0x80000000u;  // the door every walker enters by (a known, fixed vertex)
}  // namespace

int main(int argc, char** argv) {
  std::string path;
  unsigned seed = 1;
  int memory = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--scenario")
      path = v;
    else if (k == "--seed")
      seed = static_cast<unsigned>(std::atoi(v.c_str()));
    else if (k == "--memory")
      memory = std::atoi(v.c_str());
    else {
      std::cerr << "usage: drfid_orders --scenario FILE [--seed S] [--memory BYTES]\n";
      return 2;
    }
  }
  if (path.empty()) {
    std::cerr << "drfid_orders: --scenario is required\n";
    return 2;
  }
  const rescue_sim::Scenario sc = rescue_sim::loadScenario(path);
  const rescue_sim::OccupancyMap map = rescue_sim::OccupancyMap::loadYaml(sc.map_yaml);
  Recorder rec;
  std::vector<Eigen::Vector2d> starts;
  {
    rescue_sim::Simulator sim(sc, map);
    rec.sim = &sim;
    while (!sim.finished()) sim.step(rec);
  }
  const int n = static_cast<int>(sc.agents.size());
  const Eigen::Vector2d entry(sc.agents[0].x, sc.agents[0].y);
  // Each walker's measured edges (north-aligned displacement between consecutive reads), once per seed.
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  struct Walk {
    std::vector<uint32_t> from, to;
    std::vector<Eigen::Vector2d> d;
    std::vector<double> var;
    std::vector<Eigen::Vector2d> truth;
  };
  std::vector<Walk> walks(n);
  for (int w = 0; w < n; ++w) {
    const auto& reads = rec.reads[sc.agents[w].name];
    const double scale = 1.0 + 0.08 * g(rng), bias = 8.0 * M_PI / 180.0 * g(rng);
    Eigen::Vector2d prev_truth(sc.agents[w].x, sc.agents[w].y);
    uint32_t prev = kEntry;
    for (const Read& r : reads) {
      const Eigen::Vector2d t = r.truth - prev_truth;
      const double len = t.norm();
      const Eigen::Vector2d rot(std::cos(bias) * t.x() - std::sin(bias) * t.y(),
                                std::sin(bias) * t.x() + std::cos(bias) * t.y());
      walks[w].from.push_back(prev);
      walks[w].to.push_back(r.tag);
      walks[w].d.push_back(scale * rot + 0.05 * std::sqrt(len) * Eigen::Vector2d(g(rng), g(rng)));
      // The walker's own noise model: 5 cm/sqrt(m), plus 10 % of the length across for compass bias and step length.
      walks[w].var.push_back(0.05 * 0.05 * len + std::pow(0.1 * len, 2));
      walks[w].truth.push_back(r.truth);
      prev = r.tag;
      prev_truth = r.truth;
    }
  }
  const int capacity = memory > 0 ? rescue_slam::drfidCapacity(memory) : 1 << 20;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> before_sum(n, 0.0), after_sum(n, 0.0);
  int orders = 0;
  do {
    std::map<uint32_t, rescue_slam::DrfidTagImage> tags;
    for (int pos = 0; pos < n; ++pos) {
      const Walk& wk = walks[order[pos]];
      rescue_slam::DrfidGraph agent;
      for (size_t k = 0; k < wk.to.size(); ++k) {
        rescue_slam::DrfidTagImage& tag = tags[wk.to[k]];
        tag.tag = wk.to[k];
        Eigen::Matrix3d cov = Eigen::Vector3d(wk.var[k], wk.var[k], 1e-6).asDiagonal();
        drfidVisit(&tag, wk.from[k], Eigen::Vector3d(wk.d[k].x(), wk.d[k].y(), 0.0), cov, &agent, capacity);
      }
      // Dead reckoning: the walker's own chain; then its local correction with the union graph it collected.
      Eigen::Vector2d dr = entry;
      std::map<uint32_t, Eigen::Vector2d> own;
      for (size_t k = 0; k < wk.to.size(); ++k) own[wk.to[k]] = dr += wk.d[k];
      const auto corrected = rescue_slam::drfidCorrectPositions(agent, kEntry, entry, own);
      double b = 0.0, a = 0.0;
      for (size_t k = 0; k < wk.to.size(); ++k) {
        b += (own[wk.to[k]] - wk.truth[k]).norm();
        a += (corrected.at(wk.to[k]) - wk.truth[k]).norm();
      }
      before_sum[pos] += b / wk.to.size();
      after_sum[pos] += a / wk.to.size();
    }
    ++orders;
  } while (std::next_permutation(order.begin(), order.end()));
  std::cout << "{\"orders\": " << orders << ", \"memory_bytes\": " << memory
            << ", \"capacity\": " << (memory > 0 ? capacity : -1) << ", \"before_m\": [";
  for (int i = 0; i < n; ++i) std::cout << (i ? ", " : "") << before_sum[i] / orders;
  std::cout << "], \"after_m\": [";
  for (int i = 0; i < n; ++i) std::cout << (i ? ", " : "") << after_sum[i] / orders;
  std::cout << "]}" << std::endl;
  return 0;
}
