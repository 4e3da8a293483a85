// Side-camera sequences of the Lurker for visual odometry (thesis 3.4, Table 3.2): the robot drives forward,
// backward or stands (relay commands, as in the thesis's 2D runs) in a 20 x 12 m hall, and, with --ramp, over a
// 15-degree ramp and back (the 3D runs, where pitch rotates the image). Every side-camera frame is written as PGM
// with its labels.
//   vo_dataset --out DIR [--seed S] [--duration T] [--ramp]
// DIR/frames.csv columns: frame, file, t (s), command (1 forward, -1 backward, 0 none), truth_v (m/s), truth_x,
// truth_y, truth_z (m), truth_yaw, truth_pitch (rad), truth_distance (m travelled), imu_yaw (rad), speed (m/s,
// the Lurker's relay speed v_T).
#include <sys/stat.h>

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

struct Sink : SimSink {
  std::string dir;
  std::ofstream* csv = nullptr;
  const Simulator* sim = nullptr;
  int frame = 0, command = 0;
  double imu_yaw = 0.0, speed = 0.0;
  bool wantsImages() const override { return true; }
  void imu(const ImuOut& o) override { imu_yaw = o.yaw; }
  void image(const ImageOut& img) override {
    if (img.camera != "camera_side") return;
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06d.pgm", frame);
    std::ofstream f(dir + "/" + name, std::ios::binary);
    f << "P5\n" << img.width << " " << img.height << "\n255\n";
    f.write(reinterpret_cast<const char*>(img.data.data()), static_cast<std::streamsize>(img.data.size()));
    const AgentTruth& t = sim->agentTruth(0);
    char line[384];
    std::snprintf(line, sizeof line, "%d,%s,%.3f,%d,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.4f,%.5f,%.3f\n", frame, name,
                  img.stamp, command, t.v, t.pose.x, t.pose.y, t.pose.z, t.pose.yaw, t.pose.pitch, t.distance, imu_yaw,
                  speed);
    *csv << line;
    ++frame;
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::string dir;
  unsigned seed = 1;
  double duration = 60.0;
  bool ramp = false;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--ramp") {
      ramp = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::cerr << "vo_dataset: " << k << " needs a value\n";
      return 2;
    }
    const std::string v = argv[++i];
    if (k == "--out")
      dir = v;
    else if (k == "--seed")
      seed = static_cast<unsigned>(std::atoi(v.c_str()));
    else if (k == "--duration")
      duration = std::atof(v.c_str());
    else {
      std::cerr << "usage: vo_dataset --out DIR [--seed S] [--duration T] [--ramp]\n";
      return 2;
    }
  }
  if (dir.empty()) {
    std::cerr << "vo_dataset: --out DIR is required\n";
    return 2;
  }
  mkdir(dir.c_str(), 0755);
  Scenario sc;
  sc.name = "vo_dataset";
  sc.seed = seed;
  sc.duration = duration;
  AgentSpec a;
  a.type = AgentSpec::LURKER;
  a.name = "lurker1";
  a.x = ramp ? 3.0 : 10.0;
  a.y = 1.2;  // the side camera looks left (+y) onto the floor, the far wall at the top of the image
  a.theta = 0.0;
  a.speed = 0.25;
  a.lasers.clear();
  sc.agents.push_back(a);
  sc.rates.side_camera = 10.0;
  sc.camera.enabled = false;  // colour and thermal are not needed
  if (ramp) {
    // 2 m up at 15 degrees over 7.5 m, then level: the robot climbs it forward and backs down.
    HeightPrimitive r;
    r.type = HeightPrimitive::RAMP;
    r.x0 = 5.0, r.x1 = 12.5, r.y0 = 0.1, r.y1 = 4.0;
    r.axis = 0;
    r.rise = 2.0;
    sc.heights.push_back(r);
  }
  const OccupancyMap map = OccupancyMap::walledRoom(20.0, 12.0, 0.1);
  Simulator sim(sc, map);
  std::ofstream csv(dir + "/frames.csv");
  csv << "frame,file,t,command,truth_v,truth_x,truth_y,truth_z,truth_yaw,truth_pitch,truth_distance,imu_yaw,speed\n";
  Sink sink;
  sink.dir = dir;
  sink.csv = &csv;
  sink.sim = &sim;
  sink.speed = a.speed;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  double until = 0.0;
  while (!sim.finished()) {
    if (sim.elapsed() >= until) {
      // Mild tele-operation: forward half the time, backward a quarter, standing a quarter, 1.5 to 4 s each;
      // the ramp run mostly climbs and backs down.
      const double r = uni(rng);
      sink.command = r < 0.5 ? 1 : r < 0.75 ? -1 : 0;
      const double x = sim.agentTruth(0).pose.x;
      if (x > 17.0) sink.command = -1;
      if (x < 2.0) sink.command = 1;
      until = sim.elapsed() + 1.5 + 2.5 * uni(rng);
    }
    sim.commandLurker(0, sink.command, sink.command, 0, 0, 0.5);
    sim.step(sink);
  }
  std::cerr << "vo_dataset: " << sink.frame << " frames in " << dir << "\n";
  return 0;
}
