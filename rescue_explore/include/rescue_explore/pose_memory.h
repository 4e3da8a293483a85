// The visited-pose memory a tag carries for exploration (thesis 6.2.2, SPEC.md §5.2 step 4): robots write the poses
// they visited within `radius` of a tag, discretised at `resolution` in the tag's north-aligned frame (the tag's
// position, the map's axes), with saturating visit counts; robots read them back to steer away from explored space.
// A compact section with its own magic, version and CRC so that a foreign or corrupt memory is detected and never
// merged. ROS-free: the standard library, Eigen and Boost.CRC.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "rescue_explore/local_navigation.h"

namespace rescue_explore {

struct PoseMemoryOptions {
  double resolution = 0.5;  // m per memory cell (SPEC suggestion)
  double radius = 4.0;      // m, poses written around a tag (thesis)
};

// Section layout (version 1, big endian entries):
//   0..1 'R' 'P'   2 version   3 entry count   4 resolution (cm)   5 reserved (0)   6..7 CRC-16/CCITT-FALSE of the
//   other header bytes and the entries;  then 2 bytes per entry: dx (5 bit, two's complement), dy (5 bit), count
//   (6 bit, saturating at 63), in cells of the resolution relative to the tag, x east / y north (the map's axes).
constexpr int kPoseMemoryHeaderBytes = 8;
constexpr int kPoseMemoryEntryBytes = 2;
constexpr int kPoseMemoryMaxCount = 63;
constexpr int kPoseMemoryMaxOffset = 15;  // cells; -16 is representable but kept symmetric

class PoseMemory {
 public:
  explicit PoseMemory(const PoseMemoryOptions& options = PoseMemoryOptions());

  const PoseMemoryOptions& options() const { return o_; }
  // Counts one visit of `position` (map coordinates) in the memory of the tag at `tag`; false if it lies beyond the
  // radius or beyond the representable offsets.
  bool addVisit(const Eigen::Vector2d& tag, const Eigen::Vector2d& position);
  // Adds another memory's counts (same resolution; false otherwise), saturating.
  bool merge(const PoseMemory& other);
  // The remembered cells as map positions around the tag at `tag`.
  std::vector<VisitedPose> visitedPoses(const Eigen::Vector2d& tag) const;
  int size() const { return static_cast<int>(cells_.size()); }
  int count(int dx, int dy) const;
  const std::map<std::pair<int, int>, int>& cells() const { return cells_; }

  // Entries that fit in `bytes`.
  static int capacity(int bytes);
  // The section in at most `bytes` bytes. When the cells do not all fit, the most visited are kept (then the nearest
  // to the tag): they weigh most in the utility (eq 6.4). *dropped (if given) counts the cells left out.
  std::vector<uint8_t> encode(int bytes, int* dropped = nullptr) const;
  // Nothing (and *error says why) for a wrong magic, version, count, resolution or CRC. An all-zero or all-0xFF
  // section is a blank tag: an empty memory.
  static std::optional<PoseMemory> decode(const std::vector<uint8_t>& bytes, std::string* error);

 private:
  PoseMemoryOptions o_;
  std::map<std::pair<int, int>, int> cells_;  // (dx, dy) -> count
};

}  // namespace rescue_explore
