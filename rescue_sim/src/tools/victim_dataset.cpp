// Labelled scenes for victim detection (thesis 7.3.2: > 6000 evidence frames from arena videos; SPEC.md 6.5): a
// Zerg stands somewhere in a 7 x 5 m room (brick walls in view: brick is skin-coloured, the segmenter's classic
// false positive) and watches victims and the thesis's kinds of fakes for a short sequence. Scenes are
// split into the image sets of Table 7.2 (human: victims only, faked: fakes only, both) and into folds by scene.
// Victims vary in temperature, visible cues (skin, face, motion in any subset), pose (sitting or lying, any roll),
// occlusion by rubble; some fakes sit right beside another (a poster on a radiator, wood on a blanket, a cup by a
// power supply): the ambiguous cases. Layout (read by rescue_victim, documented in rescue_victim/README.md):
//   DIR/scenes.csv                     scene,fold,set
//   DIR/<scene>/camera.yaml            colour and thermal cameras (width, height, fov), frames in the sequence
//   DIR/<scene>/color_NNN.png          BGR, NNN = 000 .. frames - 1; the last is the labelled one
//   DIR/<scene>/thermal_NNN.png        mono, 0..255 = 10..50 deg C
//   DIR/<scene>/label_color.png        truth of the last colour frame: 0 background, 1 human body, 2 fake
//   DIR/<scene>/label_thermal.png      same for the thermal frame
//   DIR/<scene>/scan.csv               x,y,z: a horizontal range scan in the colour camera's optical frame (m)
//   DIR/<scene>/objects.csv            kind,type,x,y: what the scene holds (m, from the camera, map axes)
//   victim_dataset --out DIR [--scenes N] [--seed S] [--frames K]
#include <sys/stat.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <string>

#include "rescue_sim/map.h"
#include "rescue_sim/scenario.h"
#include "rescue_sim/simulator.h"

namespace {
using namespace rescue_sim;

struct NoSink : SimSink {
  bool wantsImages() const override { return false; }
};

void writePng(const std::string& path, const ImageOut& img) {
  cv::Mat m(img.height, img.width, img.channels == 3 ? CV_8UC3 : CV_8UC1, const_cast<uint8_t*>(img.data.data()));
  cv::imwrite(path, m);
}
void writeLabels(const std::string& path, const std::vector<uint8_t>& labels, int w, int h) {
  cv::imwrite(path, cv::Mat(h, w, CV_8UC1, const_cast<uint8_t*>(labels.data())));
}

struct Object {
  double x, y, radius;  // m, footprint kept clear of the other objects
};
}  // namespace

int main(int argc, char** argv) {
  std::string dir;
  unsigned seed = 1;
  int scenes = 900, frames = 8;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) {
      std::cerr << "victim_dataset: " << k << " needs a value\n";
      return 2;
    }
    const std::string v = argv[++i];
    if (k == "--out")
      dir = v;
    else if (k == "--seed")
      seed = static_cast<unsigned>(std::atoi(v.c_str()));
    else if (k == "--scenes")
      scenes = std::atoi(v.c_str());
    else if (k == "--frames")
      frames = std::max(1, std::atoi(v.c_str()));
    else {
      std::cerr << "usage: victim_dataset --out DIR [--scenes N] [--seed S] [--frames K]\n";
      return 2;
    }
  }
  if (dir.empty() || scenes < 1) {
    std::cerr << "victim_dataset: --out DIR is required (and --scenes >= 1)\n";
    return 2;
  }
  mkdir(dir.c_str(), 0755);
  std::ofstream index(dir + "/scenes.csv");
  index << "scene,fold,set\n";
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto uni = [&](double a, double b) { return a + (b - a) * u01(rng); };
  const OccupancyMap map = OccupancyMap::walledRoom(7.0, 5.0, 0.1);
  const char* set_names[3] = {"human", "faked", "both"};
  for (int n = 0; n < scenes; ++n) {
    const int set = n % 3;
    Scenario sc;
    sc.name = "victim_dataset";
    sc.seed = seed * 100003u + n;
    sc.duration = 60.0;
    sc.rates.camera = 0.0;  // rendered here, not by the schedule
    AgentSpec a;
    a.type = AgentSpec::ZERG;
    a.mode = AgentSpec::EXPLORE;  // stands still without commands
    a.name = "zerg1";
    // Half the scenes look into the room from its left part (walls 2-6 m away); the other half anywhere with any
    // heading, often along a wall at arm's length, as a robot in a corridor sees it.
    if (n % 2 == 0)
      a.x = uni(0.6, 2.5), a.y = uni(0.8, 4.2), a.theta = uni(-0.5, 0.5);
    else
      a.x = uni(0.6, 6.4), a.y = uni(0.6, 4.4), a.theta = uni(-M_PI, M_PI);
    a.lasers.clear();
    sc.agents.push_back(a);
    // The camera (the Zerg's nominal mount, 0.15 m ahead) looks along +x; objects go into its field of view, 0.5 m
    // apart.
    const Mount& mount = a.camera_color;
    const double cam_x = a.x + mount.x * std::cos(a.theta), cam_y = a.y + mount.x * std::sin(a.theta);
    std::vector<Object> objects;
    std::ofstream obj_csv;
    auto place = [&](double dmin, double dmax, double radius, double* x, double* y) {
      for (int tries = 0; tries < 200; ++tries) {
        const double d = uni(dmin, dmax), b = a.theta + uni(-0.42, 0.42) * 0.9;
        *x = cam_x + d * std::cos(b), *y = cam_y + d * std::sin(b);
        bool free = *x > 0.5 && *x < 6.5 && *y > 0.5 && *y < 4.5;  // inside the walls
        for (const Object& o : objects) free &= std::hypot(o.x - *x, o.y - *y) > o.radius + radius + 0.15;
        if (free) break;
      }
      objects.push_back({*x, *y, radius});
    };
    if (set != 1) {
      const int victims = u01(rng) < 0.7 ? 1 : 2;
      for (int k = 0; k < victims; ++k) {
        VictimSpec v;
        v.id = static_cast<uint32_t>(k + 1 + 7 * n);
        place(1.2, 3.5, kVictimScanRadius, &v.x, &v.y);
        v.temperature = uni(32.5, 37.0);  // body surface; the head shows at least 30.5 deg C (the heat class)
        v.skin = u01(rng) < 0.7, v.face = u01(rng) < 0.6, v.motion = u01(rng) < 0.5;
        v.lying = u01(rng) < 0.5;
        v.angle = v.lying ? (u01(rng) < 0.5 ? 1.0 : -1.0) * M_PI / 2 + uni(-0.4, 0.4) : uni(-0.25, 0.25);
        v.occlusion = u01(rng) < 0.5 ? 0.0 : uni(0.1, 0.55);
        sc.victims.push_back(v);
      }
    }
    if (set != 0) {
      const int fakes = 1 + static_cast<int>(u01(rng) * 3);
      for (int k = 0; k < fakes; ++k) {
        FakeSpec f;
        f.type = static_cast<FakeSpec::Type>(static_cast<int>(u01(rng) * 7) % 7);
        const double r = f.type == FakeSpec::BLANKET                                   ? 0.45
                         : f.type == FakeSpec::POWER_SUPPLY || f.type == FakeSpec::CUP ? 0.1
                                                                                       : 0.3;
        place(1.0, 4.0, r, &f.x, &f.y);
        f.angle = f.type == FakeSpec::BLANKET || f.type == FakeSpec::WOOD ? uni(-0.6, 0.6) : uni(-0.1, 0.1);
        if (f.type == FakeSpec::HEAT) f.temperature = uni(40.0, 70.0);
        if (f.type == FakeSpec::BLANKET) f.temperature = uni(30.0, 36.0);
        sc.fakes.push_back(f);
        // The ambiguous cases: a second fake of a complementary kind right beside the first.
        if (u01(rng) < 0.15) {
          FakeSpec g = f;
          static const FakeSpec::Type partner[7] = {FakeSpec::FACE, FakeSpec::HEAT,   FakeSpec::POWER_SUPPLY,
                                                    FakeSpec::WOOD, FakeSpec::MOTION, FakeSpec::BLANKET,
                                                    FakeSpec::FACE};
          g.type = partner[f.type];
          g.temperature = -1.0;
          g.x += uni(-0.15, 0.15), g.y += uni(-0.3, 0.3);
          sc.fakes.push_back(g);
          objects.push_back({g.x, g.y, fakeScanRadius(g.type)});
        }
      }
    }
    char name[32];
    std::snprintf(name, sizeof name, "scene_%05d", n);
    const std::string sd = dir + "/" + name;
    mkdir(sd.c_str(), 0755);
    Simulator sim(sc, map);
    NoSink sink;
    std::vector<uint8_t> lc, lt;
    ImageOut color, thermal;
    for (int k = 0; k < frames; ++k) {
      // 10 Hz: step the world to the next frame time.
      while (sim.elapsed() < 0.1 * k - 1e-9) sim.step(sink);
      const bool last = k + 1 == frames;
      color = sim.renderColor(0, last ? &lc : nullptr);
      thermal = sim.renderThermal(0, last ? &lt : nullptr);
      char f[64];
      std::snprintf(f, sizeof f, "/color_%03d.png", k);
      writePng(sd + f, color);
      std::snprintf(f, sizeof f, "/thermal_%03d.png", k);
      writePng(sd + f, thermal);
    }
    writeLabels(sd + "/label_color.png", lc, color.width, color.height);
    writeLabels(sd + "/label_thermal.png", lt, thermal.width, thermal.height);
    // The scan, one beam per colour column, in the colour camera's optical frame (x right, y down, z ahead): what
    // the robot's planar laser sees from the camera's position (walls, and victims and fakes in the scan plane).
    std::ofstream scan(sd + "/scan.csv");
    scan << "x,y,z\n";
    const CameraOptions& c = sc.camera;
    const double f = 0.5 * c.color_width / std::tan(0.5 * c.fov);
    const Pose3D& p = sim.agentTruth(0).pose;
    for (int u = 0; u < c.color_width; ++u) {
      const double ang = std::atan((0.5 * c.color_width - (u + 0.5)) / f);  // left positive
      const double r = sim.planarRange(cam_x, cam_y, p.yaw + ang, c.max_range);
      char line[96];
      std::snprintf(line, sizeof line, "%.4f,%.4f,%.4f\n", -r * std::sin(ang), mount.z - LaserSpec().z,
                    r * std::cos(ang));
      scan << line;
    }
    std::ofstream cam(sd + "/camera.yaml");
    cam << "color: {width: " << c.color_width << ", height: " << c.color_height << ", fov: " << c.fov << "}\n"
        << "thermal: {width: " << c.thermal_width << ", height: " << c.thermal_height << ", fov: " << c.fov << "}\n"
        << "frames: " << frames << "\n";
    std::ofstream objs(sd + "/objects.csv");
    objs << "kind,type,x,y\n";
    for (const VictimSpec& v : sc.victims)
      objs << "victim," << (v.lying ? "lying" : "sitting") << (v.skin ? "+skin" : "") << (v.face ? "+face" : "")
           << (v.motion ? "+motion" : "") << "," << v.x - cam_x << "," << v.y - cam_y << "\n";
    for (const FakeSpec& fk : sc.fakes)
      objs << "fake," << fakeTypeName(fk.type) << "," << fk.x - cam_x << "," << fk.y - cam_y << "\n";
    // Folds by scene (3): a scene's frames never straddle training and test.
    index << name << "," << (n / 3) % 3 << "," << set_names[set] << "\n";
  }
  std::cout << "victim_dataset: " << scenes << " scenes in " << dir << "\n";
  return 0;
}
