// The static world geometry: a 2D occupancy map in map_server format and a height field of ramps, stairs and step
// fields on top of it. ROS-free.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace rescue_sim {

// A map_server map (PGM + YAML). Cell (0, 0) is the lower-left cell; its lower-left corner is at origin.
class OccupancyMap {
 public:
  enum Cell : uint8_t { FREE = 0, OCCUPIED = 1, UNKNOWN = 2 };

  OccupancyMap() = default;
  OccupancyMap(int width, int height, double resolution, double origin_x, double origin_y);

  // Loads a map_server YAML (image, resolution, origin, negate, occupied_thresh, free_thresh).
  // Throws std::runtime_error with the file name and the reason on any error.
  static OccupancyMap loadYaml(const std::string& yaml_path);
  // A closed room of width x height m at the given resolution, one-cell walls on its border, origin (0, 0).
  static OccupancyMap walledRoom(double width, double height, double resolution);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  double originX() const { return origin_x_; }
  double originY() const { return origin_y_; }

  bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < width_ && j < height_; }
  Cell cell(int i, int j) const { return inside(i, j) ? cells_[j * width_ + i] : UNKNOWN; }
  void setCell(int i, int j, Cell c) {
    if (inside(i, j)) cells_[j * width_ + i] = c;
  }
  int cellX(double x) const { return static_cast<int>(std::floor((x - origin_x_) / resolution_)); }
  int cellY(double y) const { return static_cast<int>(std::floor((y - origin_y_) / resolution_)); }
  // Solid means a laser beam, a camera's view and a radio signal stop there: occupied, outside the map (the world
  // is closed), and unknown, unless the map's unknown is known to be open (setUnknownIsFree). A laser map's unknown
  // is mostly the inside of walls and blocks nobody could see into: treated as free, rays would cross them.
  bool solid(double x, double y) const { return solidCell(cellX(x), cellY(y)); }
  bool solidCell(int i, int j) const {
    if (!inside(i, j)) return true;
    const Cell c = cells_[j * width_ + i];
    return c == OCCUPIED || (c == UNKNOWN && !unknown_is_free_);
  }
  void setUnknownIsFree(bool free) { unknown_is_free_ = free; }
  bool unknownIsFree() const { return unknown_is_free_; }

  // Distance (m) from (x, y) along heading theta to the first solid cell, by exact grid traversal
  // (Amanatides & Woo); max_range if nothing is hit within it. A start inside a solid cell returns 0.
  double raycast(double x, double y, double theta, double max_range) const;
  // Number of solid cell runs crossed on the straight segment between two points (walls between them).
  int wallsBetween(double x0, double y0, double x1, double y1) const;
  // Area a robot could reach, m^2: the free cells (and the unknown ones if they count as free).
  double freeArea() const;

 private:
  int width_ = 0, height_ = 0;
  double resolution_ = 0.05, origin_x_ = 0.0, origin_y_ = 0.0;
  std::vector<Cell> cells_;
  bool unknown_is_free_ = false;
};

// Ground height (m) above the map plane from a list of primitives; where primitives overlap the highest wins.
struct HeightPrimitive {
  enum Type { RAMP, STAIRS, STEP_FIELD, BOX } type = RAMP;
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // m, axis-aligned extent in the map frame
  int axis = 0;                           // 0 = rises along +x, 1 = along +y (ramp, stairs)
  bool descending = false;                // rises along -axis instead
  double rise = 0.0;                      // m, total rise (ramp, stairs); height of a box
  double step_height = 0.17;              // m (stairs)
  double block_size = 0.2;                // m, side of one block (step field)
  double max_height = 0.15;               // m, tallest block (step field)
  uint32_t seed = 1;                      // block heights of a step field are a hash of (seed, block)
};

class HeightField {
 public:
  void add(const HeightPrimitive& p);
  const std::vector<HeightPrimitive>& primitives() const { return primitives_; }
  double height(double x, double y) const;
  // No point of the field lies higher (m): above it, a beam cannot hit the ground.
  double maxHeight() const { return max_height_; }
  // Central-difference gradient (dh/dx, dh/dy) over +-h metres.
  void gradient(double x, double y, double h, double* dx, double* dy) const;

 private:
  std::vector<HeightPrimitive> primitives_;
  double max_height_ = 0.0;
};

}  // namespace rescue_sim
