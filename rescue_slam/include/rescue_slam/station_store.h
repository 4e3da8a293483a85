// The RFID-SLAM station's part of the command post's mission store (SQLite, WAL; the same file as the command post's
// wearable data and the victim registry's victims, each component with its own tables and schema version in
// schema_versions). What the station must get back after a crash or a restart: every edge it accepted (in order),
// the operators' manual alignments, the agents' odometry it keeps for the corrected paths, and the graph's last
// solution (for the exports and a check that the re-solve lands where it was). ROS-free.
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace rescue_slam {

struct StoredEdge {
  std::string agent, from_uid, to_uid;
  uint32_t counter = 0;
  double t_from = 0.0, t_to = 0.0;  // s
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  int kind = 0;  // rescue_msgs/RfidEdge kind
};

struct StoredVertex {
  std::string uid, agent;
  double t = 0.0;
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();
};

struct StationSnapshot {
  std::vector<StoredEdge> edges;                                                    // in the order accepted
  std::map<std::string, Eigen::Vector3d> starts;                                    // last alignment per agent
  std::map<std::string, std::vector<std::pair<double, Eigen::Vector3d>>> odometry;  // per agent, by time
  bool have_solution = false;
  double chi2 = 0.0;
  std::vector<StoredVertex> vertices;  // the last solution
};

constexpr int kStationStoreSchemaVersion = 1;

class StationStore {
 public:
  StationStore();
  ~StationStore();
  StationStore(const StationStore&) = delete;
  StationStore& operator=(const StationStore&) = delete;

  // Opens (creates, migrates) the store; false and *error for a file that cannot be opened, a database of a newer
  // schema, or a failing migration.
  bool open(const std::string& path, std::string* error);
  bool isOpen() const;
  bool load(StationSnapshot* out, std::string* error) const;
  // 1: stored; 0: this edge (agent, to_uid, t_to) was stored before (a latched topic delivering it again after a
  // restart): the caller skips it; -1: not stored (*error).
  int addEdge(const StoredEdge& e, std::string* error);
  bool addAlignment(const std::string& agent, const Eigen::Vector3d& start, double t, std::string* error);
  // Odometry comes at tens of Hz: buffered, written in one transaction by flushOdometry() (the station calls it
  // once a second; what a crash loses is at most that second, which the agent's next poses cover again).
  void queueOdometry(const std::string& agent, double t, const Eigen::Vector3d& pose);
  bool flushOdometry(std::string* error);
  bool saveSolution(double chi2, const std::vector<StoredVertex>& vertices, double t, std::string* error);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rescue_slam
