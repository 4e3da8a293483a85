// The station's victim registry (SPEC.md 6.6, 7): detections from every robot clustered into victims, each attached
// to its robot's trajectory as RFID-SLAM corrects it (the corrected pose at the detection, which between two reads
// is the last read vertex carried by odometry and bent onto the next, eq 4.45), or, while no corrected trajectory
// covers the detection, to the tag the robot read last; operator reviews; persisted in SQLite so that a restart
// loses nothing. ROS-free (Eigen, OpenCV for the crops, SQLite).
#pragma once

#include <opencv2/core.hpp>

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace rescue_victim {

enum VictimState : int { VICTIM_PENDING = 0, VICTIM_CONFIRMED = 1, VICTIM_DISCARDED = 2 };

struct VictimDetection {
  std::string agent;
  uint32_t report_id = 0;
  double stamp = 0.0;                                      // s
  Eigen::Vector2d position = Eigen::Vector2d::Zero();      // m, map: the robot's estimate at the detection
  std::string tag_uid;                                     // tag read last before it ("" if none)
  Eigen::Vector2d tag_offset = Eigen::Vector2d::Zero();    // m, victim - the tag's position, map axes
  Eigen::Vector2d tag_position = Eigen::Vector2d::Zero();  // m, map: the tag where the robot believed it then
  // m, the victim in the robot's base frame at stamp (x ahead, y left); NaN when the robot's pose was unknown
  Eigen::Vector2d in_robot = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  double confidence = 0.0;
  cv::Mat color, thermal;  // crops (BGR, mono); may be empty
};

struct Victim {
  uint32_t id = 0;
  int state = VICTIM_PENDING;
  std::string note;
  std::vector<VictimDetection> detections;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();   // m, map: mean of the detections' robot estimates
  Eigen::Vector2d corrected = Eigen::Vector2d::Zero();  // m, map: mean of the detections' corrected positions
  size_t on_trajectory = 0;  // detections placed along a corrected trajectory (the rest: by their tag, or none)
  double confidence = 0.0;   // max over detections
  size_t best = 0;           // detection with the highest confidence
  std::vector<std::string> agents() const;
  double firstSeen() const;
};

struct RegistryOptions {
  double merge_distance = 1.0;        // m: a detection this close to a victim (corrected positions) is that victim
  double trajectory_tolerance = 0.5;  // s: a corrected trajectory covers a detection up to this far past its ends
};

// A trajectory in the map frame: stamps (s, ascending) and poses (x m, y m, yaw rad).
struct Trajectory {
  std::vector<double> stamps;
  std::vector<Eigen::Vector3d> poses;
  // The pose at t, interpolated (yaw the short way round); false if t lies more than tolerance outside the stamps.
  bool at(double t, double tolerance, Eigen::Vector3d* pose) const;
};

class VictimRegistry {
 public:
  explicit VictimRegistry(const RegistryOptions& options = RegistryOptions()) : options_(options) {}
  // Adds a detection (merged into the nearest victim within merge_distance, else a new one); returns its victim id.
  // A detection with a non-finite position is refused (returns 0, *error says why).
  uint32_t add(const VictimDetection& d, std::string* error = nullptr);
  // New corrected tag positions (map): every victim's corrected position is recomputed; tags not listed keep the
  // position they had when the detection was made.
  void setTagPositions(const std::map<std::string, Eigen::Vector2d>& tags);
  // An agent's trajectory as RFID-SLAM corrected it: its detections that the trajectory covers and that know where
  // the robot was (in_robot finite) are placed at the corrected pose then plus the victim's offset in the robot's
  // frame, so heading corrections move them too. Replaces the agent's previous trajectory.
  void setTrajectory(const std::string& agent, const Trajectory& trajectory);
  // CONFIRMED / DISCARDED (1, 2) by an operator. false + *error for an unknown id or action.
  bool review(uint32_t id, int state, const std::string& note, std::string* error);
  const Victim* find(uint32_t id) const;
  const std::vector<Victim>& victims() const { return victims_; }
  // For the store: victims as they were saved.
  void restore(const Victim& v);

 private:
  Eigen::Vector2d correctedOf(const VictimDetection& d, bool* on_trajectory = nullptr) const;
  void recompute(Victim* v) const;
  RegistryOptions options_;
  std::vector<Victim> victims_;
  std::map<std::string, Eigen::Vector2d> tags_;
  std::map<std::string, Trajectory> trajectories_;
  uint32_t next_id_ = 1;
};

// SQLite persistence (WAL mode, a versioned schema): every change is written at once; open() loads what is there.
// One operator review of a victim, as the store's history keeps it.
struct VictimReview {
  int state = 0;  // VICTIM_CONFIRMED / VICTIM_DISCARDED (rescue_msgs/VictimReport states)
  std::string note;
  double t = 0.0;  // s; NaN for a review migrated from schema 2 (whose time was not kept)
};

// The registry's tables in the command post's mission store (SQLite, WAL; the file the station and the command
// post write too; each component's schema version is its row of schema_versions).
class VictimStore {
 public:
  VictimStore();
  ~VictimStore();
  // Opens (creating) the database and loads its victims into *registry. false + *error if the file is not a
  // database of this schema (the registry then stays in memory only).
  bool open(const std::string& path, VictimRegistry* registry, std::string* error);
  bool saveDetection(uint32_t victim_id, const VictimDetection& d, std::string* error);
  // The victim's new state and note, and a row of its review history, in one transaction.
  bool saveReview(const Victim& v, double t, std::string* error);
  std::vector<VictimReview> reviews(uint32_t victim_id) const;
  bool isOpen() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// 1: first release; 2: detections gain the victim in the robot's frame (rx, ry; NULL when unknown); 3: the review
// history (victim_reviews), the version kept in the mission store's schema_versions.
constexpr int kVictimStoreSchemaVersion = 3;

}  // namespace rescue_victim
