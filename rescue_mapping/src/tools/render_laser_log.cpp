// Renders a CARMEN laser log into a log-odds occupancy grid at the FLASER lines' laser poses (a corrected log's
// poses are map-consistent; thesis Fig. 4.5 pattern), or at the poses of a trajectory file ("t x y theta" per scan,
// e.g. match_laser_log's output). Writes PREFIX.png, PREFIX.pgm and PREFIX.yaml (map_server).
//   render_laser_log LOG [--out PREFIX] [--resolution M] [--max-range M] [--fov RAD] [--traj FILE]
// LOG is plain text ("-" reads stdin: zcat x.log.gz | render_laser_log -). Prints a JSON line.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "rescue_mapping/map_images.h"
#include "rescue_mapping/occupancy_grid.h"

namespace {
struct Scan {
  Eigen::Vector3d pose;
  std::vector<float> ranges;
  double angle_min, angle_increment;
};

// FLASER n r_1..r_n x y theta odom_x odom_y odom_theta ...: the laser's pose follows the readings.
bool parseFlaser(const std::string& line, double fov, Scan* out) {
  std::istringstream in(line);
  std::string tag;
  int n = 0;
  if (!(in >> tag >> n) || tag != "FLASER" || n <= 1) return false;
  out->ranges.resize(n);
  for (int i = 0; i < n; ++i) {
    double r;
    if (!(in >> r)) return false;
    out->ranges[i] = static_cast<float>(r);
  }
  double x, y, th;
  if (!(in >> x >> y >> th)) return false;
  out->pose = Eigen::Vector3d(x, y, th);
  // CARMEN's 180-reading scans are 1-degree steps from -90 degrees; odd counts span the field of view exactly.
  out->angle_increment = (n % 2 == 0) ? fov / n : fov / (n - 1);
  out->angle_min = -fov / 2;
  return true;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr
        << "usage: render_laser_log LOG [--out PREFIX] [--resolution M] [--max-range M] [--fov RAD] [--traj FILE]\n";
    return 2;
  }
  const std::string path = argv[1];
  std::string out = "laser_log_map", traj;
  double resolution = 0.05, max_range = 20.0, fov = M_PI;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--out")
      out = v;
    else if (k == "--resolution")
      resolution = std::stod(v);
    else if (k == "--max-range")
      max_range = std::stod(v);
    else if (k == "--fov")
      fov = std::stod(v);
    else if (k == "--traj")
      traj = v;
    else {
      std::cerr << "render_laser_log: unknown option " << k << "\n";
      return 2;
    }
  }
  std::ifstream file;
  if (path != "-") {
    file.open(path);
    if (!file) {
      std::cerr << "render_laser_log: cannot read " << path << "\n";
      return 1;
    }
  }
  std::istream& in = path == "-" ? std::cin : file;
  std::vector<Scan> scans;
  std::string line;
  long bad = 0;
  while (std::getline(in, line)) {
    if (line.rfind("FLASER", 0) != 0) continue;
    Scan s;
    if (parseFlaser(line, fov, &s))
      scans.push_back(std::move(s));
    else
      ++bad;
  }
  if (!traj.empty()) {
    std::ifstream t(traj);
    double tt, x, y, th;
    size_t k = 0;
    while (t >> tt >> x >> y >> th && k < scans.size()) scans[k++].pose = Eigen::Vector3d(x, y, th);
    if (k != scans.size()) {
      std::cerr << "render_laser_log: " << traj << " has " << k << " poses for " << scans.size() << " scans\n";
      return 1;
    }
  }
  if (scans.empty()) {
    std::cerr << "render_laser_log: no FLASER lines in " << path << "\n";
    return 1;
  }
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& s : scans) {
    lo = lo.cwiseMin(s.pose.head<2>());
    hi = hi.cwiseMax(s.pose.head<2>());
  }
  const double reach = std::min(max_range, 30.0);
  lo -= Eigen::Vector2d::Constant(reach);
  hi += Eigen::Vector2d::Constant(reach);
  rescue_mapping::OccupancyGridOptions o;
  o.resolution = resolution;
  o.width = static_cast<int>(std::ceil((hi.x() - lo.x()) / resolution));
  o.height = static_cast<int>(std::ceil((hi.y() - lo.y()) / resolution));
  rescue_mapping::OccupancyGrid grid(o, lo);
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& s : scans) grid.insertScan(s.pose, s.ranges, s.angle_min, s.angle_increment, 0.01, max_range);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::string err;
  if (!grid.writeMapServer(out + ".pgm", out + ".yaml", &err) ||
      !rescue_mapping::writePng(out + ".png", rescue_mapping::occupancyImage(grid), &err)) {
    std::cerr << "render_laser_log: " << err << "\n";
    return 1;
  }
  std::cout << "{\"scans\": " << scans.size() << ", \"bad_lines\": " << bad << ", \"width\": " << o.width
            << ", \"height\": " << o.height << ", \"resolution\": " << resolution << ", \"seconds\": " << secs
            << ", \"png\": \"" << out << ".png\"}" << std::endl;
  return 0;
}
