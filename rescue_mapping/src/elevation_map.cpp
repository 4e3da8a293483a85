#include "rescue_mapping/elevation_map.h"

#include <algorithm>

namespace rescue_mapping {

ElevationMap::ElevationMap(const ElevationMapOptions& options, const Eigen::Vector2d& center) : o_(options) {
  o_.cells = std::max(3, o_.cells);
  cells_.resize(static_cast<size_t>(o_.cells) * o_.cells);
  dirty_flag_.assign(cells_.size(), 0);
  touched_flag_.assign(cells_.size(), 0);
  // Cell lattice through the map origin, so maps of one frame line up cell for cell.
  const double half = 0.5 * o_.cells * o_.cell_size;
  origin_ = Eigen::Vector2d(std::floor((center.x() - half) / o_.cell_size) * o_.cell_size,
                            std::floor((center.y() - half) / o_.cell_size) * o_.cell_size);
}

void ElevationMap::addMotion(double distance, double angle) {
  if (std::isfinite(distance)) travelled_ += std::abs(distance);
  if (std::isfinite(angle)) turned_ += std::abs(angle);
}

double ElevationMap::inflatedVariance(int i, int j) const {
  const ElevationCell& c = cells_[index(i, j)];
  if (!c.known()) return std::numeric_limits<double>::quiet_NaN();
  // Eq 5.15 with the running integrals of eq 5.16 stored at the update: d(t-k) = I_d(t) - I_d(k). (The thesis keeps
  // a table of I(t) at fixed time steps; storing I(k) in the cell is exact and needs no table.)
  return c.variance + o_.variance_per_meter * (travelled_ - c.travelled_at_update) +
         o_.variance_per_radian * (turned_ - c.turned_at_update);
}

std::vector<uint32_t> ElevationMap::takeTouched() {
  for (uint32_t k : touched_) touched_flag_[k] = 0;
  std::vector<uint32_t> out;
  out.swap(touched_);
  return out;
}

void ElevationMap::markDirty(size_t k) {
  if (!touched_flag_[k]) {
    touched_flag_[k] = 1;
    touched_.push_back(static_cast<uint32_t>(k));
  }
  if (dirty_flag_[k]) return;
  dirty_flag_[k] = 1;
  dirty_.push_back(static_cast<uint32_t>(k));
}

ElevationMap::Update ElevationMap::updateCell(int i, int j, double z, double var_z) {
  const size_t k = index(i, j);
  ElevationCell& c = cells_[k];
  var_z = std::max(var_z, o_.min_variance);
  if (std::isnan(c.mean_height)) {
    c.mean_height = static_cast<float>(z);
    c.mean_variance = static_cast<float>(var_z);
  } else {
    c.mean_height = static_cast<float>((var_z * c.mean_height + c.mean_variance * z) / (var_z + c.mean_variance));
    c.mean_variance = static_cast<float>(c.mean_variance * var_z / (c.mean_variance + var_z));
  }
  Update u;
  if (!c.known()) {
    c.height = static_cast<float>(z);
    c.variance = static_cast<float>(var_z);
    u = Update::INITIALISED;
  } else {
    const double var = inflatedVariance(i, j);  // lazily inflated (eq 5.15)
    const double diff = z - c.height;
    const double gate_var = o_.gate_with_observation_variance ? var + var_z : var;
    const bool outside = diff * diff > o_.gate_c * o_.gate_c * gate_var;  // d_M > c, on the prior estimate [A21]
    if (outside && diff > 0.0) {
      // A higher surface (the top of a wall, a step): it replaces the estimate (eq 5.12).
      c.height = static_cast<float>(z);
      c.variance = static_cast<float>(var_z);
      u = Update::REPLACED;
    } else if (outside) {
      // Lower than the estimate beyond the gate (the foot of a wall seen from afar): ignored (eq 5.13), and the
      // cell keeps its age.
      return Update::IGNORED;
    } else {
      c.height = static_cast<float>((var_z * c.height + var * z) / (var_z + var));  // eq 5.14
      c.variance = static_cast<float>(var * var_z / (var + var_z));
      u = Update::FUSED;
    }
  }
  c.travelled_at_update = static_cast<float>(travelled_);
  c.turned_at_update = static_cast<float>(turned_);
  markDirty(k);
  return u;
}

ElevationScanStats ElevationMap::insertScan(const Eigen::Isometry3d& sensor_in_map, const std::vector<float>& ranges,
                                            double angle_min, double angle_increment, double sensor_height_variance) {
  ElevationScanStats s;
  s.beams = static_cast<int>(ranges.size());
  if (!sensor_in_map.matrix().allFinite() || !std::isfinite(sensor_height_variance)) {
    s.rejected = s.beams;
    return s;
  }
  const Eigen::Matrix3d r = sensor_in_map.linear();
  const Eigen::Vector3d p = sensor_in_map.translation();
  const double sd2 = o_.sigma_range * o_.sigma_range, sa2 = o_.sigma_tilt * o_.sigma_tilt;
  // Only the map's z row of R matters for heights: z = p_z + d * (r20 cb + r21 sb).
  const double r20 = r(2, 0), r21 = r(2, 1), r22 = r(2, 2);
  for (int k = 0; k < s.beams; ++k) {
    const double d = ranges[k];
    if (!(d >= o_.range_min && d < o_.range_max)) {  // also NaN, inf (no return: no height)
      ++s.rejected;
      continue;
    }
    const double b = angle_min + k * angle_increment;
    const double cb = std::cos(b), sb = std::sin(b);
    const Eigen::Vector3d e = p + d * (r.col(0) * cb + r.col(1) * sb);
    int i, j;
    if (!cellOf(e.x(), e.y(), &i, &j)) {
      ++s.outside;
      continue;
    }
    // Jacobians of the end point's height: along the beam (range) and about the laser's own y axis (pitch):
    // d/dd = R_z . u,  d/dalpha = R_z . (y x u) d = R_z . (0, 0, -d cos b). Level robot: -sin(alpha), -d cos(alpha)
    // (eq 5.9).
    const double dz_dd = r20 * cb + r21 * sb;
    const double dz_da = -r22 * d * cb;
    const double var_z = dz_dd * dz_dd * sd2 + dz_da * dz_da * sa2 + sensor_height_variance;
    ++s.used;
    switch (updateCell(i, j, e.z(), var_z)) {
      case Update::INITIALISED: ++s.initialised; break;
      case Update::REPLACED: ++s.replaced; break;
      case Update::IGNORED: ++s.ignored; break;
      case Update::FUSED: ++s.fused; break;
    }
  }
  return s;
}

bool ElevationMap::cellOf(double x, double y, int* i, int* j) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  *i = static_cast<int>(std::floor((x - origin_.x()) / o_.cell_size));
  *j = static_cast<int>(std::floor((y - origin_.y()) / o_.cell_size));
  return inside(*i, *j);
}

bool ElevationMap::heightAt(double x, double y, double* h, double* var, bool inflated) const {
  int i, j;
  if (!cellOf(x, y, &i, &j) || !cells_[index(i, j)].known()) return false;
  *h = cells_[index(i, j)].height;
  *var = inflated ? inflatedVariance(i, j) : cells_[index(i, j)].variance;
  return true;
}

bool ElevationMap::groundHeight(double x, double y, double max_spread, double* h, double* var) const {
  int i, j;
  if (!cellOf(x, y, &i, &j)) return false;
  double lo = 1e300, hi = -1e300, sw = 0.0, swh = 0.0;
  int known = 0;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      if (!inside(i + di, j + dj)) continue;
      const ElevationCell& c = cells_[index(i + di, j + dj)];
      if (!c.known()) continue;
      ++known;
      lo = std::min<double>(lo, c.height);
      hi = std::max<double>(hi, c.height);
      const double w = 1.0 / std::max<double>(c.mean_variance, o_.min_variance);
      sw += w;
      swh += w * c.mean_height;
    }
  if (known < 5 || hi - lo > max_spread) return false;
  *h = swh / sw;
  // The cells' errors are not independent (the same pose error in each): the variance of one, not of the mean.
  *var = known / sw;
  return true;
}

float ElevationMap::smoothCell(int i, int j) const {
  // Eq 5.17: w = 1 / (2^(|di|+|dj|) sigma^2): 1/s^2 at the centre, 1/2s^2 at the edges, 1/4s^2 at the corners.
  double sw = 0.0, swh = 0.0;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      const int ii = i + di, jj = j + dj;
      if (!inside(ii, jj)) continue;
      const ElevationCell& c = cells_[index(ii, jj)];
      if (!c.known()) continue;
      const double w = 1.0 / ((1 << (std::abs(di) + std::abs(dj))) * std::max<double>(c.variance, o_.min_variance));
      sw += w;
      swh += w * c.height;
    }
  return sw > 0.0 ? static_cast<float>(swh / sw) : std::numeric_limits<float>::quiet_NaN();
}

size_t ElevationMap::updateSmoothing() {
  // The smoothed value of a cell depends on its 3x3 neighbourhood: recompute each cell next to a modified one once.
  std::vector<uint32_t> recompute;
  recompute.reserve(dirty_.size() * 3);
  for (uint32_t k : dirty_) dirty_flag_[k] = 0;
  for (uint32_t k : dirty_) {
    const int i = static_cast<int>(k % o_.cells), j = static_cast<int>(k / o_.cells);
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int ii = i + di, jj = j + dj;
        if (!inside(ii, jj)) continue;
        const size_t n = index(ii, jj);
        if (dirty_flag_[n] == 2) continue;
        dirty_flag_[n] = 2;
        recompute.push_back(static_cast<uint32_t>(n));
      }
  }
  for (uint32_t n : recompute)
    cells_[n].smoothed = smoothCell(static_cast<int>(n % o_.cells), static_cast<int>(n / o_.cells));
  for (uint32_t n : recompute) dirty_flag_[n] = 0;
  dirty_.clear();
  return recompute.size();
}

void ElevationMap::smoothAll() {
  for (int j = 0; j < o_.cells; ++j)
    for (int i = 0; i < o_.cells; ++i) cells_[index(i, j)].smoothed = smoothCell(i, j);
  for (uint32_t k : dirty_) dirty_flag_[k] = 0;
  dirty_.clear();
}

void ElevationMap::recenter(double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) return;
  const int ci = static_cast<int>(std::floor((x - origin_.x()) / o_.cell_size));
  const int cj = static_cast<int>(std::floor((y - origin_.y()) / o_.cell_size));
  const int si = ci - o_.cells / 2, sj = cj - o_.cells / 2;
  if (si == 0 && sj == 0) return;
  std::vector<ElevationCell> moved(cells_.size());
  for (int j = 0; j < o_.cells; ++j)
    for (int i = 0; i < o_.cells; ++i) {
      const int oi = i + si, oj = j + sj;
      if (inside(oi, oj)) moved[index(i, j)] = cells_[index(oi, oj)];
    }
  cells_.swap(moved);
  origin_ += o_.cell_size * Eigen::Vector2d(si, sj);
  // Pending smoothing work and the cells touched since the last patch move with their cells.
  auto shift = [&](std::vector<uint32_t>* list, std::vector<uint8_t>* flag) {
    std::vector<uint32_t> moved_list;
    for (uint32_t k : *list) {
      (*flag)[k] = 0;
      const int i = static_cast<int>(k % o_.cells) - si, j = static_cast<int>(k / o_.cells) - sj;
      if (inside(i, j)) moved_list.push_back(static_cast<uint32_t>(index(i, j)));
    }
    for (uint32_t k : moved_list) (*flag)[k] = 1;
    list->swap(moved_list);
  };
  shift(&dirty_, &dirty_flag_);
  shift(&touched_, &touched_flag_);
}

bool ElevationMap::recenterIfNear(double x, double y, double margin) {
  const double side = o_.cells * o_.cell_size;
  const Eigen::Vector2d rel = Eigen::Vector2d(x, y) - origin_;
  if (rel.x() > margin && rel.y() > margin && rel.x() < side - margin && rel.y() < side - margin) return false;
  recenter(x, y);
  return true;
}

Eigen::Vector2d beamToHeight(double d, double alpha, double h_r, double sigma_d, double sigma_alpha, double* var_z) {
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  // Eq 5.3 and the z row of eq 5.8: grad F = [[cos a, -d sin a], [-sin a, -d cos a]].
  if (var_z) *var_z = sa * sa * sigma_d * sigma_d + d * d * ca * ca * sigma_alpha * sigma_alpha;
  return Eigen::Vector2d(d * ca, h_r - d * sa);
}

}  // namespace rescue_mapping
