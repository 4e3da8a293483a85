// The multi-robot topological map (thesis 6.3, SPEC.md §5.4): RFID tags, robot starts and victims as vertices,
// traversed connections as edges with a displacement and its covariance. Robots exchange their maps when in radio
// range; each edge's displacement is the information-weighted mean of every measurement of it ([A27]):
//   D_ij = C^-1 sum_k Sigma_k^-1 d_k,  C = sum_k Sigma_k^-1.
// Measurements carry a key (who measured, which one), so exchanging maps again and again counts each once.
// ROS-free: Eigen.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rescue_explore/graph.h"

namespace rescue_explore {

enum class VertexKind { TAG, START, VICTIM };

struct EdgeMeasurement {
  std::string from, to;                                      // vertex ids
  Eigen::Vector2d displacement = Eigen::Vector2d::Zero();    // m, position of `to` minus `from`, map axes
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();  // m^2
};

struct MergedEdge {
  std::string from, to;  // from < to
  Eigen::Vector2d displacement = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  int measurements = 0;
};

class TopologicalMap {
 public:
  // Adds a vertex (or updates its kind). Ids are tag UIDs, "start/<agent>", "victim/<id>".
  void addVertex(const std::string& id, VertexKind kind);
  bool hasVertex(const std::string& id) const { return kinds_.count(id) != 0; }
  // Adds one measurement under `key` (e.g. "<agent>/<sequence>"); a key already held is ignored (false). Both ends
  // are added as tags if unknown. Refused (std::invalid_argument) if not finite, a self-edge, or the covariance is
  // not symmetric positive definite.
  bool addMeasurement(const std::string& key, const EdgeMeasurement& m);
  // Takes every measurement and vertex of `other` it lacks; returns how many measurements were new.
  int merge(const TopologicalMap& other);
  // Drops a vertex with its measurements (a tag found unobservable).
  void removeVertex(const std::string& id);

  std::vector<MergedEdge> edges() const;
  const std::map<std::string, VertexKind>& vertices() const { return kinds_; }
  const std::map<std::string, EdgeMeasurement>& measurements() const { return measurements_; }

  // The graph of merged edges with their lengths |D_ij| (for the planners); vertex ids as in this map.
  WeightedGraph graph() const;
  // Positions of the vertices connected to `root` (which is at `root_position`), chained along the shortest paths.
  std::map<std::string, Eigen::Vector2d> positions(
      const std::string& root, const Eigen::Vector2d& root_position = Eigen::Vector2d::Zero()) const;
  // The vertex ids along the shortest path, empty if unreachable.
  std::vector<std::string> shortestPath(const std::string& from, const std::string& to) const;

 private:
  std::map<std::string, VertexKind> kinds_;
  std::map<std::string, EdgeMeasurement> measurements_;  // by key
};

// One robot's own share of the topological map (SPEC.md §5.6: "on a change r_i -> r_i+1 ... E <- E u {(r_i, r_i+1)}"):
// each change of the tag it perceives adds the measured displacement between the two reads, in north-aligned axes
// (the tags' frame, as for the pose memory), with a drift covariance growing with the distance driven. Teammates'
// maps are merged in; positions come out in the robot's odometry frame (its own tags where it read them).
struct RobotTopoMapOptions {
  double odom_heading = 0.0;       // rad, heading of the odometry frame's x axis in the map (north)
  double sigma_base = 0.05;        // m, standard deviation of a displacement at zero distance
  double sigma_per_sqrt_m = 0.05;  // m/sqrt(m): variance grows by sigma_per_sqrt_m^2 per metre driven
};

class RobotTopoMap {
 public:
  RobotTopoMap(const std::string& agent, const RobotTopoMapOptions& options);
  // The robot's start (a START vertex "start/<agent>"), odom frame; its first tag is joined to it.
  void setStart(const Eigen::Vector2d& odom_xy);
  // A teammate's start, known from the team file as an offset from this robot's start (north-aligned axes, m): the
  // edge between the two START vertices joins the robots' maps before they share a tag. Both robots add the same
  // measurement (one key per pair), so an exchange counts it once.
  void addTeammateStart(const std::string& mate, const Eigen::Vector2d& north_offset);
  // A read of tag `uid` with the robot at odom_xy: true if it is another tag than the current one (an edge added).
  bool read(const std::string& uid, const Eigen::Vector2d& odom_xy);
  int merge(const TopologicalMap& other) { return map_.merge(other); }
  const TopologicalMap& map() const { return map_; }
  const std::string& at() const { return at_; }
  const std::string& startId() const { return start_id_; }
  // Positions of every vertex connected to this robot's start or first tag, odom frame.
  std::map<std::string, Eigen::Vector2d> positions() const;
  // [A25]: this robot's displacement since its last read (north-aligned axes), for its teammates ...
  Eigen::Vector2d displacementSinceRead(const Eigen::Vector2d& odom_xy) const { return toNorth(odom_xy - at_xy_); }
  // ... and a teammate placed in this robot's odom frame from its last tag and its displacement since: nothing if
  // that tag is not connected to this robot's map.
  std::optional<Eigen::Vector2d> placeTeammate(const std::string& uid, const Eigen::Vector2d& north_displacement) const;

 private:
  Eigen::Vector2d toNorth(const Eigen::Vector2d& v) const;
  Eigen::Vector2d fromNorth(const Eigen::Vector2d& v) const;
  std::string agent_, start_id_, at_;
  RobotTopoMapOptions o_;
  TopologicalMap map_;
  std::optional<Eigen::Vector2d> start_;
  Eigen::Vector2d at_xy_ = Eigen::Vector2d::Zero();
  std::map<std::string, Eigen::Vector2d> own_;  // first read position of each own tag, odom frame
  long serial_ = 0;
};

}  // namespace rescue_explore
