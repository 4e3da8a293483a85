// Real-time elevation mapping from a laser tilted down (thesis 5.3, SPEC 4.3): every beam becomes a height
// observation with a linearised variance (eqs 5.3-5.9, through the sensor's full 3D pose); each cell is a Kalman
// filter with a Mahalanobis gate that keeps the highest surface (eqs 5.10-5.14); a cell's variance grows with the
// distance and angle the robot travelled since its last update (eqs 5.15-5.16, applied lazily when the cell is next
// observed or read); a 3x3 certainty-weighted smoothing (eqs 5.17-5.18) runs incrementally over the modified cells.
// The map rolls with the robot by whole cells. ROS-free: Eigen only.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

namespace rescue_mapping {

struct ElevationMapOptions {
  double cell_size = 0.05;  // m (SPEC 4.3.6: with 300 cells a 15 m square)
  int cells = 300;          // cells per side (thesis timing at N = 300)
  double gate_c = 1.0;      // Mahalanobis gate c (thesis)
  // Gate on sqrt(var_cell + var_obs) instead of the printed sqrt(var_cell) (SPEC 4.3.2 option).
  bool gate_with_observation_variance = false;
  double sigma_range = 0.01;               // m, laser range noise (URG +-10 mm)
  double sigma_tilt = 0.5 * M_PI / 180.0;  // rad, vibration of the servo-held laser's pitch
  // Motion-dependent variance growth (eq 5.15): m^2 per m travelled and m^2 per rad turned since the last update.
  // SPEC 4.3.3 starts from (0.15 m)^2/m, the 3D error of visual odometry; a cell's height error from a position error
  // is that error times the local slope, so a tenth of it: tuned with bench/elevation_accuracy.
  double variance_per_meter = 0.15 * 0.15 * 0.1;
  double variance_per_radian = 0.05 * 0.05;
  double range_min = 0.02, range_max = 4.0;  // m, readings outside are skipped
  double min_variance = 1e-6;                // m^2, floor of an observation's variance
};

struct ElevationCell {
  float height = std::numeric_limits<float>::quiet_NaN();    // m, NaN = never observed
  float variance = std::numeric_limits<float>::quiet_NaN();  // m^2 at the last update (not yet inflated)
  float travelled_at_update = 0.0f;  // I_d: distance the robot had travelled at the last update (m)
  float turned_at_update = 0.0f;     // I_alpha: angle it had turned (rad)
  float smoothed = std::numeric_limits<float>::quiet_NaN();  // eq 5.18, NaN where no neighbour is known
  // Every observation fused, without the gate and the maximum rule: an unbiased mean surface for the pose
  // tracker's height correction (the maximum rule keeps the upper of noisy readings, and correcting the robot's
  // height from it, which the next readings are measured from, ratchets upwards).
  float mean_height = std::numeric_limits<float>::quiet_NaN();
  float mean_variance = std::numeric_limits<float>::quiet_NaN();
  bool known() const { return !std::isnan(height); }
};

struct ElevationScanStats {
  int beams = 0, used = 0, rejected = 0, outside = 0;
  int initialised = 0, replaced = 0, ignored = 0, fused = 0;
};

class ElevationMap {
 public:
  enum class Update { INITIALISED, REPLACED, IGNORED, FUSED };

  // center: map coordinates the map is centred on at first.
  explicit ElevationMap(const ElevationMapOptions& options = ElevationMapOptions(),
                        const Eigen::Vector2d& center = Eigen::Vector2d::Zero());
  const ElevationMapOptions& options() const { return o_; }
  int cells() const { return o_.cells; }
  double cellSize() const { return o_.cell_size; }
  const Eigen::Vector2d& origin() const { return origin_; }  // corner of cell (0, 0), m

  // The robot moved: distance (m) and heading change (rad) since the last call. Their absolute values accumulate
  // into the running integrals I_d, I_alpha of eq 5.16.
  void addMotion(double distance, double angle);
  double travelled() const { return travelled_; }
  double turned() const { return turned_; }

  // One height observation z (m) with variance var_z (m^2) of cell (i, j): eqs 5.10-5.16.
  Update updateCell(int i, int j, double z, double var_z);
  // One scan of the tilted laser. sensor_in_map: the laser's pose in the map (from the robot's 3D pose and the
  // mount); beam k points at angle_min + k * angle_increment about the laser's z axis. Each end point's height
  // variance is propagated from the range and the laser's pitch noise through that pose (reduces to eq 5.9 for a
  // level robot); sensor_height_variance (the pose estimate's height variance, m^2) is added.
  ElevationScanStats insertScan(const Eigen::Isometry3d& sensor_in_map, const std::vector<float>& ranges,
                                double angle_min, double angle_increment, double sensor_height_variance = 0.0);

  bool cellOf(double x, double y, int* i, int* j) const;
  bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < o_.cells && j < o_.cells; }
  Eigen::Vector2d cellCenter(int i, int j) const { return origin_ + o_.cell_size * Eigen::Vector2d(i + 0.5, j + 0.5); }
  const ElevationCell& cell(int i, int j) const { return cells_[index(i, j)]; }
  // Variance inflated by the motion since the cell's last update (eq 5.15); NaN if unknown.
  double inflatedVariance(int i, int j) const;
  // Height and variance at a map position; false if outside or unknown. The variance is inflated by the motion
  // since the cell's update (eq 5.15) unless `inflated` is false: the 3D pose tracker's height correction wants
  // the variance of the observation itself, since its own prediction already carries the drift since then.
  bool heightAt(double x, double y, double* h, double* var, bool inflated = true) const;

  // The ground under a robot at (x, y) for its height correction (thesis 5.3.5): the certainty-weighted mean of the
  // mean surfaces (ElevationCell::mean_height) of the known cells of the 3x3 block there and a variance, if at least
  // 5 are known and their (maximum-rule) heights span at most max_spread (m): at an edge (a stair, a block of a step
  // field) the robot may stand on either side, so edges give nothing. Variances are the observations' own (not
  // inflated): the tracker's own prediction carries its drift since then.
  bool groundHeight(double x, double y, double max_spread, double* h, double* var) const;

  // Eq 5.17-5.18 over the cells modified since the last call and their 8 neighbours (incremental smoothing).
  // Returns the number of cells recomputed.
  size_t updateSmoothing();
  // The same over the whole map (for comparison with the thesis's full pass).
  void smoothAll();
  size_t modifiedCells() const { return dirty_.size(); }
  // Cells updated since the last call (for cutting patches, global_elevation.h), and clears the list.
  std::vector<uint32_t> takeTouched();
  const std::vector<uint32_t>& touchedCells() const { return touched_; }  // the same, without clearing
  static void cellOfIndex(uint32_t k, int cells, int* i, int* j) {
    *i = static_cast<int>(k % cells), *j = static_cast<int>(k / cells);
  }

  // Rolls the map so that (x, y) lies in its centre cell, by whole cells; cells that stay keep their values.
  void recenter(double x, double y);
  // Recentres when (x, y) is closer than margin (m) to the border.
  bool recenterIfNear(double x, double y, double margin);

 private:
  size_t index(int i, int j) const { return static_cast<size_t>(j) * o_.cells + i; }
  void markDirty(size_t k);
  float smoothCell(int i, int j) const;
  ElevationMapOptions o_;
  Eigen::Vector2d origin_;
  std::vector<ElevationCell> cells_;
  std::vector<uint8_t> dirty_flag_;
  std::vector<uint32_t> dirty_;
  std::vector<uint8_t> touched_flag_;
  std::vector<uint32_t> touched_;
  double travelled_ = 0.0, turned_ = 0.0;
};

// Height of a beam end point and its variance, planar form of eqs 5.3-5.9: range d, effective downward pitch alpha
// (tilt + robot pitch), laser mounting height h_r. Returns (horizontal distance d_x, height z); *var_z as eq 5.9.
Eigen::Vector2d beamToHeight(double d, double alpha, double h_r, double sigma_d, double sigma_alpha, double* var_z);

}  // namespace rescue_mapping
