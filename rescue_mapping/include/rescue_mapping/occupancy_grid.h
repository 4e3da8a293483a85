// Log-odds occupancy grids (thesis 5.2.1, SPEC 4.1-4.2): the inverse sensor model of eq 5.2 along each laser beam
// (free before the end, occupied at the end, max-range readings clear only), a grid that rolls with the robot by
// whole cells (the local 4 m grid of thesis 6.2.1), a Gaussian-inflated planning copy, and map_server PGM+YAML
// output. ROS-free: Eigen only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rescue_mapping {

struct OccupancyGridOptions {
  double resolution = 0.04;     // m per cell (thesis: 40 mm)
  int width = 100;              // cells along x (thesis: 4 m square)
  int height = 100;             // cells along y
  double p_occupied = 0.8;      // inverse sensor model at the beam end (eq 5.2)
  double p_free = 0.2;          // before the end
  double p_prior = 0.5;         // cells the beam does not cover
  double log_odds_clamp = 5.0;  // |L| bound, so that a cell can change its mind (SPEC 4.1)
};

struct ScanInsertStats {
  int beams = 0, hits = 0, max_range = 0, rejected = 0;  // rejected: NaN, negative, below range_min
};

class OccupancyGrid {
 public:
  // origin: map coordinates of the corner of cell (0, 0) (m).
  explicit OccupancyGrid(const OccupancyGridOptions& options = OccupancyGridOptions(),
                         const Eigen::Vector2d& origin = Eigen::Vector2d::Zero());

  const OccupancyGridOptions& options() const { return o_; }
  int width() const { return o_.width; }
  int height() const { return o_.height; }
  double resolution() const { return o_.resolution; }
  const Eigen::Vector2d& origin() const { return origin_; }

  bool cellOf(double x, double y, int* i, int* j) const;
  Eigen::Vector2d cellCenter(int i, int j) const;
  bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < o_.width && j < o_.height; }

  // One beam from (x0, y0) to (x1, y1) in map coordinates: the cells before the end are observed free; the end cell
  // is observed occupied if `hit` (else, a max-range reading, it is free too). Clipped to the grid.
  void insertRay(double x0, double y0, double x1, double y1, bool hit);
  // A planar scan from a sensor at pose (x, y, yaw) in the map. Readings at or beyond range_max clear up to
  // range_max without marking an end; NaN, infinite-below-range and negative readings are counted and skipped.
  ScanInsertStats insertScan(const Eigen::Vector3d& sensor_pose, const std::vector<float>& ranges, double angle_min,
                             double angle_increment, double range_min, double range_max);

  float logOdds(int i, int j) const { return log_odds_[index(i, j)]; }
  double probability(int i, int j) const;
  bool explored(int i, int j) const { return explored_[index(i, j)] != 0; }
  // nav_msgs/OccupancyGrid convention: 0..100, -1 unexplored.
  int8_t occupancyValue(int i, int j) const;
  std::vector<int8_t> occupancyValues() const;

  // Rolls the grid so that (x, y) lies in its centre cell, moving by whole cells: cells that stay inside keep their
  // values, cells that enter are unexplored. The origin stays on the cell lattice (no sub-cell drift).
  void recenter(double x, double y);

  // map_server format: PGM (254 free, 0 occupied, 205 unknown) and its YAML (image, resolution, origin, thresholds).
  bool writeMapServer(const std::string& pgm_path, const std::string& yaml_path, std::string* error) const;

 private:
  size_t index(int i, int j) const { return static_cast<size_t>(j) * o_.width + i; }
  void update(int i, int j, float delta);
  OccupancyGridOptions o_;
  Eigen::Vector2d origin_;
  float l_occ_, l_free_;
  std::vector<float> log_odds_;
  std::vector<uint8_t> explored_;
};

// The planning copy (SPEC 4.2): occupancy probabilities (unexplored as `unknown_value`) spread with a Gaussian
// profile of std sigma (m), truncated at truncate_sigmas: each cell takes the largest neighbour probability weighted
// by exp(-d^2 / 2 sigma^2). Not a plain convolution, which would average a one-cell wall down to a passable value;
// this keeps walls at their probability and makes their surroundings costly. Row-major, same layout as the grid.
std::vector<float> inflatedProbabilities(const OccupancyGrid& grid, double sigma, double truncate_sigmas = 3.0,
                                         float unknown_value = 0.5f);

// The planning copy as nav_msgs/OccupancyGrid values: 0..100, and -1 where the cell was never observed and no wall
// nearby makes it costlier than the unknown value (planners and frontier searches must tell unknown from free).
std::vector<int8_t> planningValues(const OccupancyGrid& grid, double sigma, double truncate_sigmas = 3.0);

}  // namespace rescue_mapping
