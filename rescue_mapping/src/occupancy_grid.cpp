#include "rescue_mapping/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <fstream>

namespace rescue_mapping {

namespace {
float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }
}  // namespace

OccupancyGrid::OccupancyGrid(const OccupancyGridOptions& options, const Eigen::Vector2d& origin)
    : o_(options), origin_(origin) {
  o_.width = std::max(1, o_.width);
  o_.height = std::max(1, o_.height);
  const float prior = logit(o_.p_prior);
  l_occ_ = logit(o_.p_occupied) - prior;
  l_free_ = logit(o_.p_free) - prior;
  log_odds_.assign(static_cast<size_t>(o_.width) * o_.height, 0.0f);
  explored_.assign(log_odds_.size(), 0);
}

bool OccupancyGrid::cellOf(double x, double y, int* i, int* j) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  *i = static_cast<int>(std::floor((x - origin_.x()) / o_.resolution));
  *j = static_cast<int>(std::floor((y - origin_.y()) / o_.resolution));
  return inside(*i, *j);
}

Eigen::Vector2d OccupancyGrid::cellCenter(int i, int j) const {
  return origin_ + o_.resolution * Eigen::Vector2d(i + 0.5, j + 0.5);
}

void OccupancyGrid::update(int i, int j, float delta) {
  const size_t k = index(i, j);
  log_odds_[k] =
      std::clamp(log_odds_[k] + delta, static_cast<float>(-o_.log_odds_clamp), static_cast<float>(o_.log_odds_clamp));
  explored_[k] = 1;
}

void OccupancyGrid::insertRay(double x0, double y0, double x1, double y1, bool hit) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  // Cell coordinates (may lie outside the grid); Bresenham over the integer lattice, clipped cell by cell.
  const double r = o_.resolution;
  int i = static_cast<int>(std::floor((x0 - origin_.x()) / r)),
      j = static_cast<int>(std::floor((y0 - origin_.y()) / r));
  const int i1 = static_cast<int>(std::floor((x1 - origin_.x()) / r)),
            j1 = static_cast<int>(std::floor((y1 - origin_.y()) / r));
  const int di = std::abs(i1 - i), dj = -std::abs(j1 - j), si = i < i1 ? 1 : -1, sj = j < j1 ? 1 : -1;
  int err = di + dj;
  // A beam longer than the grid's diagonal can only leave it: bound the walk.
  int steps = di - dj + 1;
  while (steps-- > 0) {
    if (i == i1 && j == j1) break;
    if (inside(i, j)) update(i, j, l_free_);
    const int e2 = 2 * err;
    if (e2 >= dj) err += dj, i += si;
    if (e2 <= di) err += di, j += sj;
  }
  if (inside(i1, j1)) update(i1, j1, hit ? l_occ_ : l_free_);
}

ScanInsertStats OccupancyGrid::insertScan(const Eigen::Vector3d& pose, const std::vector<float>& ranges,
                                          double angle_min, double angle_increment, double range_min,
                                          double range_max) {
  ScanInsertStats s;
  if (!pose.allFinite()) {
    s.rejected = static_cast<int>(ranges.size());
    return s;
  }
  for (size_t k = 0; k < ranges.size(); ++k) {
    ++s.beams;
    double d = ranges[k];
    bool hit = true;
    if (std::isnan(d) || d < 0.0 || (std::isfinite(d) && d < range_min)) {
      ++s.rejected;
      continue;
    }
    if (!std::isfinite(d) || d >= range_max) {
      d = range_max;  // no return: the beam saw free space up to its reach
      hit = false;
      ++s.max_range;
    } else {
      ++s.hits;
    }
    const double a = pose.z() + angle_min + k * angle_increment;
    insertRay(pose.x(), pose.y(), pose.x() + d * std::cos(a), pose.y() + d * std::sin(a), hit);
  }
  return s;
}

double OccupancyGrid::probability(int i, int j) const {
  const double l = log_odds_[index(i, j)] + logit(o_.p_prior);
  return 1.0 - 1.0 / (1.0 + std::exp(l));
}

int8_t OccupancyGrid::occupancyValue(int i, int j) const {
  if (!explored(i, j)) return -1;
  return static_cast<int8_t>(std::lround(100.0 * probability(i, j)));
}

std::vector<int8_t> OccupancyGrid::occupancyValues() const {
  std::vector<int8_t> v(log_odds_.size());
  for (int j = 0; j < o_.height; ++j)
    for (int i = 0; i < o_.width; ++i) v[index(i, j)] = occupancyValue(i, j);
  return v;
}

void OccupancyGrid::recenter(double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) return;
  const int ci = static_cast<int>(std::floor((x - origin_.x()) / o_.resolution));
  const int cj = static_cast<int>(std::floor((y - origin_.y()) / o_.resolution));
  const int si = ci - o_.width / 2, sj = cj - o_.height / 2;  // shift in cells
  if (si == 0 && sj == 0) return;
  std::vector<float> l(log_odds_.size(), 0.0f);
  std::vector<uint8_t> e(log_odds_.size(), 0);
  for (int j = 0; j < o_.height; ++j)
    for (int i = 0; i < o_.width; ++i) {
      const int oi = i + si, oj = j + sj;  // the old cell now at (i, j)
      if (!inside(oi, oj)) continue;
      l[index(i, j)] = log_odds_[index(oi, oj)];
      e[index(i, j)] = explored_[index(oi, oj)];
    }
  log_odds_.swap(l);
  explored_.swap(e);
  origin_ += o_.resolution * Eigen::Vector2d(si, sj);
}

bool OccupancyGrid::writeMapServer(const std::string& pgm_path, const std::string& yaml_path,
                                   std::string* error) const {
  std::ofstream pgm(pgm_path, std::ios::binary);
  if (!pgm) {
    if (error) *error = "cannot write " + pgm_path;
    return false;
  }
  pgm << "P5\n# rescue_mapping occupancy grid, " << o_.resolution << " m/cell\n"
      << o_.width << " " << o_.height << "\n255\n";
  // PGM rows run top to bottom; map_server puts the image's last row at the origin.
  for (int j = o_.height - 1; j >= 0; --j)
    for (int i = 0; i < o_.width; ++i) {
      // map_saver's rule on the 0..100 values: >= 65 occupied, <= 25 free, else unknown.
      const int8_t q = occupancyValue(i, j);
      const uint8_t v = q < 0 ? 205 : q >= 65 ? 0 : q <= 25 ? 254 : 205;
      pgm.put(static_cast<char>(v));
    }
  std::ofstream yaml(yaml_path);
  if (!pgm || !yaml) {
    if (error) *error = "cannot write " + yaml_path;
    return false;
  }
  std::string image = pgm_path.substr(pgm_path.find_last_of('/') + 1);
  yaml << "image: " << image << "\nresolution: " << o_.resolution << "\norigin: [" << origin_.x() << ", " << origin_.y()
       << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  return static_cast<bool>(yaml);
}

std::vector<float> inflatedProbabilities(const OccupancyGrid& grid, double sigma, double truncate_sigmas,
                                         float unknown_value) {
  const int w = grid.width(), h = grid.height();
  std::vector<float> p(static_cast<size_t>(w) * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      p[static_cast<size_t>(j) * w + i] =
          grid.explored(i, j) ? static_cast<float>(grid.probability(i, j)) : unknown_value;
  const int r = std::max(0, static_cast<int>(std::ceil(truncate_sigmas * sigma / grid.resolution())));
  if (r == 0 || sigma <= 0.0) return p;
  // Separable Gaussian, weights normalised by the kernel's peak so that an isolated wall cell keeps its
  // probability at its centre and spreads exp(-d^2 / 2 sigma^2) of it around.
  std::vector<float> k(2 * r + 1);
  for (int t = -r; t <= r; ++t) {
    const double d = t * grid.resolution();
    k[t + r] = static_cast<float>(std::exp(-0.5 * d * d / (sigma * sigma)));
  }
  auto dilate = [&](const std::vector<float>& in, bool along_x) {
    std::vector<float> out(in.size());
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        float best = 0.0f;
        for (int t = -r; t <= r; ++t) {
          const int ii = along_x ? i + t : i, jj = along_x ? j : j + t;
          if (ii < 0 || jj < 0 || ii >= w || jj >= h) continue;
          best = std::max(best, k[t + r] * in[static_cast<size_t>(jj) * w + ii]);
        }
        out[static_cast<size_t>(j) * w + i] = best;
      }
    return out;
  };
  // A max of Gaussian-weighted values (a grey-level dilation with a Gaussian profile): separable because
  // exp(-(dx^2+dy^2)/2s^2) = exp(-dx^2/2s^2) exp(-dy^2/2s^2).
  return dilate(dilate(p, true), false);
}

std::vector<int8_t> planningValues(const OccupancyGrid& grid, double sigma, double truncate_sigmas) {
  const float unknown = 0.5f;
  const auto p = inflatedProbabilities(grid, sigma, truncate_sigmas, unknown);
  std::vector<int8_t> v(p.size());
  for (int j = 0; j < grid.height(); ++j)
    for (int i = 0; i < grid.width(); ++i) {
      const size_t k = static_cast<size_t>(j) * grid.width() + i;
      const bool known = grid.explored(i, j) || p[k] > unknown + 0.005f;
      v[k] = known ? static_cast<int8_t>(std::lround(100.0 * p[k])) : static_cast<int8_t>(-1);
    }
  return v;
}

}  // namespace rescue_mapping
