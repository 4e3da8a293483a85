// The station's victim registry (SPEC.md 6.6, 7): detections from every robot clustered into victims, each attached
// to the RFID tag its robot read last so that it moves with the corrected RFID graph; operator reviews; persisted in
// SQLite so that a restart loses nothing. ROS-free (Eigen, OpenCV for the crops, SQLite).
#pragma once

#include <opencv2/core.hpp>

#include <Eigen/Core>
#include <cstdint>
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
  double confidence = 0.0;
  cv::Mat color, thermal;  // crops (BGR, mono); may be empty
};

struct Victim {
  uint32_t id = 0;
  int state = VICTIM_PENDING;
  std::string note;
  std::vector<VictimDetection> detections;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();   // m, map: mean of the detections' robot estimates
  Eigen::Vector2d corrected = Eigen::Vector2d::Zero();  // m, map: mean of tag (corrected) + offset
  double confidence = 0.0;                              // max over detections
  size_t best = 0;                                      // detection with the highest confidence
  std::vector<std::string> agents() const;
  double firstSeen() const;
};

struct RegistryOptions {
  double merge_distance = 1.0;  // m: a detection this close to a victim (corrected positions) is that victim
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
  // CONFIRMED / DISCARDED (1, 2) by an operator. false + *error for an unknown id or action.
  bool review(uint32_t id, int state, const std::string& note, std::string* error);
  const Victim* find(uint32_t id) const;
  const std::vector<Victim>& victims() const { return victims_; }
  // For the store: victims as they were saved.
  void restore(const Victim& v);

 private:
  Eigen::Vector2d correctedOf(const VictimDetection& d) const;
  void recompute(Victim* v) const;
  RegistryOptions options_;
  std::vector<Victim> victims_;
  std::map<std::string, Eigen::Vector2d> tags_;
  uint32_t next_id_ = 1;
};

// SQLite persistence (WAL mode, a versioned schema): every change is written at once; open() loads what is there.
class VictimStore {
 public:
  VictimStore();
  ~VictimStore();
  // Opens (creating) the database and loads its victims into *registry. false + *error if the file is not a
  // database of this schema (the registry then stays in memory only).
  bool open(const std::string& path, VictimRegistry* registry, std::string* error);
  bool saveDetection(uint32_t victim_id, const VictimDetection& d, std::string* error);
  bool saveReview(const Victim& v, std::string* error);
  bool isOpen() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

constexpr int kVictimStoreSchemaVersion = 1;

}  // namespace rescue_victim
