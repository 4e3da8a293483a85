#include "rescue_sim/map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

namespace rescue_sim {

OccupancyMap::OccupancyMap(int width, int height, double resolution, double origin_x, double origin_y)
    : width_(width),
      height_(height),
      resolution_(resolution),
      origin_x_(origin_x),
      origin_y_(origin_y),
      cells_(static_cast<size_t>(width) * height, FREE) {
  if (width <= 0 || height <= 0 || !(resolution > 0.0))
    throw std::runtime_error("OccupancyMap: bad size or resolution");
}

OccupancyMap OccupancyMap::walledRoom(double width, double height, double resolution) {
  OccupancyMap m(static_cast<int>(std::lround(width / resolution)), static_cast<int>(std::lround(height / resolution)),
                 resolution, 0.0, 0.0);
  for (int i = 0; i < m.width(); ++i) m.setCell(i, 0, OCCUPIED), m.setCell(i, m.height() - 1, OCCUPIED);
  for (int j = 0; j < m.height(); ++j) m.setCell(0, j, OCCUPIED), m.setCell(m.width() - 1, j, OCCUPIED);
  return m;
}

OccupancyMap OccupancyMap::loadYaml(const std::string& yaml_path) {
  YAML::Node y;
  try {
    y = YAML::LoadFile(yaml_path);
  } catch (const std::exception& e) { throw std::runtime_error("map " + yaml_path + ": " + e.what()); }
  for (const char* key : {"image", "resolution", "origin"})
    if (!y[key]) throw std::runtime_error("map " + yaml_path + ": missing key '" + key + "'");
  std::string image = y["image"].as<std::string>();
  if (!image.empty() && image[0] != '/') {
    const size_t slash = yaml_path.find_last_of('/');
    if (slash != std::string::npos) image = yaml_path.substr(0, slash + 1) + image;
  }
  const double res = y["resolution"].as<double>();
  const std::vector<double> origin = y["origin"].as<std::vector<double>>();
  if (origin.size() < 2) throw std::runtime_error("map " + yaml_path + ": origin needs [x, y, yaw]");
  const bool negate = y["negate"] ? y["negate"].as<int>() != 0 : false;
  const double occ_th = y["occupied_thresh"] ? y["occupied_thresh"].as<double>() : 0.65;
  const double free_th = y["free_thresh"] ? y["free_thresh"].as<double>() : 0.196;
  const cv::Mat img = cv::imread(image, cv::IMREAD_GRAYSCALE);
  if (img.empty()) throw std::runtime_error("map " + yaml_path + ": cannot read image " + image);
  OccupancyMap m(img.cols, img.rows, res, origin[0], origin[1]);
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      const double p = img.at<uint8_t>(r, c) / 255.0;
      const double occ = negate ? p : 1.0 - p;
      // Image row 0 is the top of the map (largest y).
      m.setCell(c, img.rows - 1 - r, occ > occ_th ? OCCUPIED : occ < free_th ? FREE : UNKNOWN);
    }
  }
  return m;
}

double OccupancyMap::raycast(double x, double y, double theta, double max_range) const {
  const double dx = std::cos(theta), dy = std::sin(theta);
  // Work in cell units.
  const double gx = (x - origin_x_) / resolution_, gy = (y - origin_y_) / resolution_;
  int i = static_cast<int>(std::floor(gx)), j = static_cast<int>(std::floor(gy));
  if (solidCell(i, j)) return 0.0;
  const int step_i = dx > 0 ? 1 : -1, step_j = dy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double t_delta_x = dx != 0.0 ? std::abs(1.0 / dx) : inf;
  const double t_delta_y = dy != 0.0 ? std::abs(1.0 / dy) : inf;
  double t_max_x = dx > 0 ? (i + 1 - gx) * t_delta_x : dx < 0 ? (gx - i) * t_delta_x : inf;
  double t_max_y = dy > 0 ? (j + 1 - gy) * t_delta_y : dy < 0 ? (gy - j) * t_delta_y : inf;
  const double t_end = max_range / resolution_;
  while (true) {
    double t;
    if (t_max_x < t_max_y) {
      t = t_max_x;
      t_max_x += t_delta_x;
      i += step_i;
    } else {
      t = t_max_y;
      t_max_y += t_delta_y;
      j += step_j;
    }
    if (t >= t_end) return max_range;
    if (solidCell(i, j)) return t * resolution_;
  }
}

int OccupancyMap::wallsBetween(double x0, double y0, double x1, double y1) const {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int n = std::max(1, static_cast<int>(std::ceil(len / (0.5 * resolution_))));
  int walls = 0;
  bool in_wall = false;
  for (int k = 0; k <= n; ++k) {
    const double f = static_cast<double>(k) / n;
    const bool s = solid(x0 + f * (x1 - x0), y0 + f * (y1 - y0));
    if (s && !in_wall) ++walls;
    in_wall = s;
  }
  return walls;
}

double OccupancyMap::freeArea() const {
  size_t n = std::count(cells_.begin(), cells_.end(), FREE);
  if (unknown_is_free_) n += std::count(cells_.begin(), cells_.end(), UNKNOWN);
  return n * resolution_ * resolution_;
}

namespace {
// A stable integer hash (no std::hash: its values are not specified across library versions).
uint32_t mix(uint32_t a, uint32_t b, uint32_t c) {
  uint64_t h = 1469598103934665603ull;
  for (uint32_t v : {a, b, c}) {
    h ^= v;
    h *= 1099511628211ull;
    h ^= h >> 29;
  }
  return static_cast<uint32_t>(h ^ (h >> 32));
}
}  // namespace

void HeightField::add(const HeightPrimitive& p) {
  primitives_.push_back(p);
  max_height_ = std::max(max_height_, p.type == HeightPrimitive::STEP_FIELD ? p.max_height : p.rise);
}

double HeightField::height(double x, double y) const {
  double best = 0.0;
  for (const HeightPrimitive& p : primitives_) {
    if (x < p.x0 || x >= p.x1 || y < p.y0 || y >= p.y1) continue;
    double along = p.axis == 0 ? (x - p.x0) / (p.x1 - p.x0) : (y - p.y0) / (p.y1 - p.y0);
    if (p.descending) along = 1.0 - along;
    double h = 0.0;
    switch (p.type) {
      case HeightPrimitive::RAMP: h = along * p.rise; break;
      case HeightPrimitive::STAIRS: {
        const int steps = std::max(1, static_cast<int>(std::round(p.rise / p.step_height)));
        // steps + 1 treads: the first at ground level, the last at the full rise.
        h = std::min(steps, static_cast<int>(std::floor(along * (steps + 1)))) * (p.rise / steps);
        break;
      }
      case HeightPrimitive::BOX: h = p.rise; break;
      case HeightPrimitive::STEP_FIELD: {
        const int bi = static_cast<int>(std::floor((x - p.x0) / p.block_size));
        const int bj = static_cast<int>(std::floor((y - p.y0) / p.block_size));
        // Heights in multiples of a quarter of max_height, like the wooden blocks of a NIST step field.
        const uint32_t level = mix(p.seed, static_cast<uint32_t>(bi), static_cast<uint32_t>(bj)) % 5;
        h = level * 0.25 * p.max_height;
        break;
      }
    }
    best = std::max(best, h);
  }
  return best;
}

void HeightField::gradient(double x, double y, double h, double* dx, double* dy) const {
  *dx = (height(x + h, y) - height(x - h, y)) / (2.0 * h);
  *dy = (height(x, y + h) - height(x, y - h)) / (2.0 * h);
}

}  // namespace rescue_sim
