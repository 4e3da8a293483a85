// Local navigation and exploration on a robot's rolling planning grid (thesis 6.2.1-6.2.2, SPEC.md §5.1-5.2): A* with
// the occupancy-weighted cost of eq 6.1 and teammate costs, frontier clusters, and the frontier utility of
// eqs 6.2-6.4 with the visited-pose memory read from RFID tags. ROS-free: the standard library and Eigen.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rescue_explore {

// A grid in nav_msgs/OccupancyGrid's convention: row-major from the corner cell at `origin`, values 0..100 (percent
// occupied) or -1 (never observed). The local costmap of rescue_mapping's local grid arrives this way.
struct PlanningGrid {
  int width = 0, height = 0;
  double resolution = 0.04;                          // m per cell
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // m, map coordinates of the corner of cell (0, 0)
  std::vector<int8_t> values;                        // width * height

  bool valid() const { return width > 0 && height > 0 && resolution > 0.0 && values.size() == size_t(width) * height; }
  bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < width && j < height; }
  bool cellOf(const Eigen::Vector2d& p, int* i, int* j) const;
  Eigen::Vector2d center(int i, int j) const;
  int8_t value(int i, int j) const { return values[size_t(j) * width + i]; }
  bool unknown(int i, int j) const { return value(i, j) < 0; }
  // Occupancy probability; never observed counts as `unknown_probability`.
  double occupancy(int i, int j, double unknown_probability = 0.5) const;
};

struct Cell {
  int i, j;
  bool operator==(const Cell& o) const { return i == o.i && j == o.j; }
};

struct GridPathOptions {
  double occ_block = 0.65;         // cells at or above this occupancy are not entered
  double alpha_occ = 5.0;          // eq 6.1: step cost d (1 + alpha_occ occ)
  double unknown_occupancy = 0.5;  // occupancy taken for never-observed cells
  double teammate_cost = 10.0;     // added per step into a cell within teammate_radius of a teammate
  double teammate_radius = 0.6;    // m
  int max_expansions = 200000;     // bound on the search (a 4 m grid at 4 cm has 10 000 cells)
};

struct GridPath {
  bool found = false;
  std::string reason;                   // why not, if not found
  std::vector<Cell> cells;              // start to goal
  std::vector<Eigen::Vector2d> points;  // their centres, m
  double cost = 0.0;                    // eq 6.1 plus teammate costs
  double length = 0.0;                  // m along the cell centres
  int expansions = 0;
};

// A* from `start` to `goal` (map coordinates, m) on the 8-connected grid with Euclidean heuristic. d is the Manhattan
// distance between cell centres (thesis 6.2.1), so a diagonal step costs 2 resolutions; the Euclidean heuristic
// stays admissible ([A24]). The start cell is always left, even if occupied (a robot inside an inflated wall must
// be able to back out of it).
GridPath planGridPath(const PlanningGrid& grid, const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                      const std::vector<Eigen::Vector2d>& teammates, const GridPathOptions& options);

struct FrontierOptions {
  double free_threshold = 0.3;      // observed cells below this occupancy are free
  int min_cluster_cells = 3;        // smaller clusters are noise
  int max_cluster_cells = 25;       // a longer frontier is split into pieces of at most this many cells (a room's
                                    // whole open side would otherwise be one target at its middle)
  bool border_is_frontier = false;  // observed free cells on the grid's border count too: on a rolling local grid
                                    // what lies beyond its border is unknown to the robot
};

struct Frontier {
  std::vector<Cell> cells;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // m, map coordinates
  Eigen::Vector2d target = Eigen::Vector2d::Zero();    // m, the cluster's cell nearest its centroid (reachable)
};

// Never-observed cells next to an observed free cell (4-neighbourhood), and with border_is_frontier the free cells
// on the grid's border, clustered 8-connected.
std::vector<Frontier> findFrontiers(const PlanningGrid& grid, const FrontierOptions& options);

// A visited pose remembered by a tag, with its visit count (thesis 6.2.2).
struct VisitedPose {
  Eigen::Vector2d position;  // m, map coordinates
  int count = 1;
};

struct UtilityOptions {
  double gamma1 = 1.0;        // weight of the heading term F_a
  double gamma2 = 0.5;        // weight of the visited-pose term F_v
  double min_distance = 0.1;  // m, d <- max(d, min_distance) in F_v
};

// F_a(delta) = max(0, 1 - |delta| / pi): 1 straight ahead, 0 behind.
double headingMembership(double delta);
// F_v(l) = sum over the visited poses of count / max(d(l, p), min_distance) (eq 6.4).
double visitedPoseTerm(const Eigen::Vector2d& location, const std::vector<VisitedPose>& visited, double min_distance);
// U(f) = gamma1 F_a(|phi - theta|) - gamma2 F_v(f) (eqs 6.2-6.3 with the sign of [A26]); robot = (x, y, theta).
double frontierUtility(const Eigen::Vector3d& robot, const Eigen::Vector2d& frontier,
                       const std::vector<VisitedPose>& visited, const UtilityOptions& options);

struct ExplorationChoice {
  bool found = false;
  std::string reason;
  int frontier = -1;  // index into the frontiers given
  double utility = 0.0;
  GridPath path;
  int tried = 0;  // frontiers whose path was searched
};

// Orders the frontiers by utility (plus bonus[k] if given: the explorer's commitment to its current target) and
// takes the best one that A* reaches (thesis 6.2.2, step 3).
ExplorationChoice chooseFrontier(const PlanningGrid& grid, const Eigen::Vector3d& robot,
                                 const std::vector<Frontier>& frontiers, const std::vector<VisitedPose>& visited,
                                 const std::vector<Eigen::Vector2d>& teammates, const UtilityOptions& utility,
                                 const GridPathOptions& path, const std::vector<double>* bonus = nullptr);

}  // namespace rescue_explore
