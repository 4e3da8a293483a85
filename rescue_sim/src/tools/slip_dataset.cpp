// Labelled wheel data for the Zerg slip classifier (thesis 3.3, Table 3.1): a Zerg in an open 40 x 40 m hall drives
// the six situations of the thesis -- slippery floor / dry concrete x straight / turn / (de)acceleration -- and every
// encoder sample is written with its ground truth. Slip comes from the wheel-ground contact model of rescue_sim
// (wheel_ground.h): in a slip run the whole hall is one of the slippery surfaces (wet floor, loose debris, paper
// sheets, steel plate, sand; its friction scaled by 0.8-1.2), like the thesis's floors (newspaper, cardboard, steel).
//   slip_dataset --runs N --seed S --duration T --out FILE.csv
//   slip_dataset --fig38 --seed S --out FILE.csv    one 30 m straight run, slippery from 10 to 20 m (thesis Fig 3.8)
// Columns: run, situation (straight|turn|accelerate), slip_zone (0|1), t (s), ticks_lf, ticks_rf, ticks_lr,
// ticks_rr, ticks_per_meter, v_lf, v_rf, v_lr, v_rr (m/s), imu_yaw (rad), slipping (ground truth 0|1: the wheels'
// mean speed off the body's by more than the scenario's slip_threshold, 5 %), slip_ratio (ground truth, the largest
// |slip ratio| of a wheel), truth_x,
// truth_y, truth_yaw (m, m, rad), truth_v (m/s).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <string>

#include "rescue_sim/map.h"
#include "rescue_sim/scenario.h"
#include "rescue_sim/simulator.h"

namespace {

using namespace rescue_sim;

OccupancyMap hall(double size) {
  OccupancyMap m(static_cast<int>(size / 0.1), static_cast<int>(size / 0.1), 0.1, 0.0, 0.0);
  for (int i = 0; i < m.width(); ++i) {
    m.setCell(i, 0, OccupancyMap::OCCUPIED);
    m.setCell(i, m.height() - 1, OccupancyMap::OCCUPIED);
    m.setCell(0, i, OccupancyMap::OCCUPIED);
    m.setCell(m.width() - 1, i, OccupancyMap::OCCUPIED);
  }
  return m;
}

struct Recorder : SimSink {
  std::ofstream* out = nullptr;
  int run = 0;
  std::string situation;
  int zone = 0;
  double yaw = 0.0;
  TruthOut last_truth;
  const Simulator* sim = nullptr;
  bool wantsImages() const override { return false; }
  void imu(const ImuOut& o) override { yaw = o.yaw; }
  void wheels(const WheelOut& w) override {
    const AgentTruth& t = sim->agentTruth(0);
    char line[512];
    std::snprintf(line, sizeof line,
                  "%d,%s,%d,%.3f,%d,%d,%d,%d,%.3f,%.5f,%.5f,%.5f,%.5f,%.6f,%d,%.4f,%.5f,%.5f,%.6f,%.5f\n", run,
                  situation.c_str(), zone, w.stamp, w.ticks[0], w.ticks[1], w.ticks[2], w.ticks[3], w.ticks_per_meter,
                  w.velocity[0], w.velocity[1], w.velocity[2], w.velocity[3], yaw, w.slipping ? 1 : 0,
                  std::max(std::max(std::abs(w.slip_ratio[0]), std::abs(w.slip_ratio[1])),
                           std::max(std::abs(w.slip_ratio[2]), std::abs(w.slip_ratio[3]))),
                  t.pose.x, t.pose.y, t.pose.yaw, t.v);
    *out << line;
  }
};

}  // namespace

int main(int argc, char** argv) {
  int runs = 10;
  unsigned seed = 1;
  double duration = 15.0;
  std::string out_path;
  bool fig38 = false;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--fig38") {
      fig38 = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::cerr << "slip_dataset: " << k << " needs a value\n";
      return 2;
    }
    const std::string v = argv[++i];
    if (k == "--runs")
      runs = std::atoi(v.c_str());
    else if (k == "--seed")
      seed = static_cast<unsigned>(std::atoi(v.c_str()));
    else if (k == "--duration")
      duration = std::atof(v.c_str());
    else if (k == "--out")
      out_path = v;
    else {
      std::cerr << "usage: slip_dataset [--fig38] --runs N --seed S --duration T --out FILE.csv\n";
      return 2;
    }
  }
  if (out_path.empty()) {
    std::cerr << "slip_dataset: --out FILE.csv is required\n";
    return 2;
  }
  std::ofstream out(out_path);
  out << "run,situation,slip_zone,t,ticks_lf,ticks_rf,ticks_lr,ticks_rr,ticks_per_meter,v_lf,v_rf,v_lr,v_rr,imu_yaw,"
         "slipping,slip_ratio,truth_x,truth_y,truth_yaw,truth_v\n";
  const OccupancyMap map = hall(40.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const char* situations[3] = {"straight", "turn", "accelerate"};
  int run_id = 0;
  if (fig38) {
    // Straight east at 0.4 m/s from x = 5; the floor is slippery between x = 15 and 25 (10 to 20 m into the run).
    Scenario sc;
    sc.name = "slip_fig38";
    sc.seed = seed;
    sc.duration = 75.0;
    AgentSpec a;
    a.type = AgentSpec::ZERG;
    a.name = "zerg1";
    a.x = 5.0;
    a.y = 20.0;
    a.lasers.clear();
    sc.agents.push_back(a);
    SlipperyZone z;
    z.area = Rect{15.0, 25.0, 0.0, 40.0};
    surfacePreset("paper_sheets", &z.surface);  // newspapers on the floor, as in the thesis's arena (3.6.1)
    sc.slippery.push_back(z);
    Simulator sim(sc, map);
    Recorder rec;
    rec.out = &out;
    rec.run = 0;
    rec.situation = "straight";
    rec.zone = 1;
    rec.sim = &sim;
    while (!sim.finished()) {
      sim.commandVelocity(0, sim.agentTruth(0).pose.x < 35.0 ? 0.4 : 0.0, 0.0, 0.5);
      sim.step(rec);
    }
    std::cerr << "slip_dataset: the Fig 3.8 run written to " << out_path << "\n";
    return 0;
  }
  for (int r = 0; r < runs; ++r) {
    for (int s = 0; s < 3; ++s) {
      for (int zone = 0; zone < 2; ++zone) {
        Scenario sc;
        sc.name = "slip_dataset";
        sc.seed = seed * 1000 + run_id;
        sc.duration = duration;
        AgentSpec a;
        a.type = AgentSpec::ZERG;
        a.name = "zerg1";
        a.x = 20.0;
        a.y = 20.0;
        a.theta = 2 * M_PI * uni(rng);
        a.lasers.clear();  // no laser needed: faster
        sc.agents.push_back(a);
        if (zone) {
          SlipperyZone z;
          z.area = Rect{0.0, 40.0, 0.0, 40.0};
          static const char* floors[] = {"wet_floor", "loose_debris", "paper_sheets", "steel_plate", "sand"};
          surfacePreset(floors[static_cast<int>(uni(rng) * 5) % 5], &z.surface);
          z.surface.friction *= 0.8 + 0.4 * uni(rng);
          sc.slippery.push_back(z);
        }
        Simulator sim(sc, map);
        Recorder rec;
        rec.out = &out;
        rec.run = run_id;
        rec.situation = situations[s];
        rec.zone = zone;
        rec.sim = &sim;
        const double v0 = 0.15 + 0.35 * uni(rng), w0 = (uni(rng) < 0.5 ? -1 : 1) * (0.3 + 0.5 * uni(rng));
        const double period = 2.0 + 2.0 * uni(rng);
        while (!sim.finished()) {
          const double t = sim.elapsed();
          double v = v0, w = 0.0;
          if (s == 1) v = 0.5 * v0, w = w0;
          if (s == 2) v = v0 * (0.5 + 0.5 * std::sin(2 * M_PI * t / period));  // continuous speed-up and slow-down
          sim.commandVelocity(0, v, w, 0.5);
          sim.step(rec);
        }
        ++run_id;
      }
    }
  }
  std::cerr << "slip_dataset: " << run_id << " runs written to " << out_path << "\n";
  return 0;
}
