// DRFID-SLAM (thesis 4.4, SPEC 3.12): the RFID graph carried in the tags' own memory, so agents share it without
// radio. Entries are keyed by (from tag, managing tag, managing tag's counter), so however an estimate travels from
// tag to tag and agent to agent it is counted once (Algorithm 2). A compact binary tag image with a version byte and
// a CRC-16 fits the thesis's 2048-bit tags; a corrupt or foreign image is detected and never merged. ROS-free.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>

namespace rescue_slam {

// The 32-bit key a tag or an agent's start goes by in tag memory. A tag (its 64-bit ISO 15693 UID as 16 hex digits):
// FNV-1a over the UID's 8 bytes, top bit cleared. A start ("start/<agent>"): FNV-1a over the string, top bit set.
// Not the UID's low 32 bits: UIDs issued in series (per agent, per batch) differ in the middle bytes, and their
// low words collide. Two of n tags share a 31-bit key with probability about n^2 / 2^32 (2e-4 for 1000 tags).
uint32_t drfidKey(const std::string& uid);
inline bool drfidIsStart(uint32_t key) { return (key & 0x80000000u) != 0; }

struct DrfidEntry {
  uint32_t from = 0;    // key (drfidKey) of the tag the agent came from, or of its start
  uint32_t to = 0;      // key of the managing tag (the one written when the agent arrived)
  uint8_t counter = 0;  // the managing tag's counter at the write (wraps after 256 writes to one tag; by then the
                        // entry it could collide with has long left the 8-entry tag)
  Eigen::Vector3d d = Eigen::Vector3d::Zero();  // pose of `to` in the frame of `from` (m, m, rad)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::tuple<uint32_t, uint32_t, uint8_t> key() const { return {from, to, counter}; }
};

// What one tag holds.
struct DrfidTagImage {
  uint32_t tag = 0;                 // this tag's key (a copied image from another tag is foreign)
  uint8_t counter = 0;              // C_k: incremented after each managed write
  std::vector<DrfidEntry> entries;  // managed first is not required; `managed` says which are
  std::vector<bool> managed;        // parallel to entries
};

// Binary layout (little endian), version 1:
//   0..1 'R' 'D'   2 version   3 entry count   4 counter   5 reserved (0)   6..9 tag key
//   10..11 managed bitmap (bit i: entry i is managed)   12..13 reserved (0)   14..15 CRC-16/CCITT-FALSE of all other
//   bytes of the header and the entries;  then 27 bytes per entry: from (4), to (4), counter (1), dx, dy (int16, cm),
//   dtheta (int16, 1e-4 rad), covariance xx, xy, xt, yy, yt, tt (6 x IEEE half float).
constexpr int kDrfidHeaderBytes = 16;
constexpr int kDrfidEntryBytes = 27;
constexpr uint8_t kDrfidVersion = 1;
// Entries that fit in memory_bytes (at most 16: the managed bitmap).
int drfidCapacity(int memory_bytes);

std::vector<uint8_t> encodeDrfid(const DrfidTagImage& image, int memory_bytes);
// Decodes a tag's memory; nothing (and *error says why) if the magic, version, count, CRC or tag UID is wrong.
// An all-zero or all-0xFF memory is a blank tag: returns an empty image of that tag.
std::optional<DrfidTagImage> decodeDrfid(const std::vector<uint8_t>& bytes, uint32_t expected_tag, std::string* error);

uint16_t crc16Ccitt(const uint8_t* data, size_t n);
uint16_t floatToHalf(float f);
float halfToFloat(uint16_t h);

// An agent's (or a tag's) set of entries, without duplicates by key.
class DrfidGraph {
 public:
  // Adds e unless an entry with its key is there. Returns true if added.
  bool add(const DrfidEntry& e);
  bool contains(const DrfidEntry& e) const;
  const std::vector<DrfidEntry>& entries() const { return entries_; }
  void unite(const std::vector<DrfidEntry>& other) {
    for (const auto& e : other) add(e);
  }

 private:
  std::vector<DrfidEntry> entries_;
};

// Algorithm 2 at tag k: the agent arrives from tag `from` with its edge estimate (d, cov). The managed entry gets
// k's counter (then incremented); then the agent's entries the tag lacks are copied in as propagated. When the tag
// is full, the oldest propagated entries make room; managed entries are never dropped (the oldest managed one goes
// only when nothing else is left). The agent then unites the tag's entries and its own new edge into its graph.
void drfidVisit(DrfidTagImage* tag, uint32_t from, const Eigen::Vector3d& d, const Eigen::Matrix3d& cov,
                DrfidGraph* agent, int capacity);

// Edges written to tags are north-aligned (in the map's axes), so that edges of agents whose headings differ can be
// joined at a shared tag without knowing each one's heading there: the displacement d (in the frame of the agent's
// previous observation, whose map heading is heading_from) is rotated into map axes; its heading change is kept.
// The covariance is rotated with it; the heading's own uncertainty at the tag is not folded in (small against the
// step-length noise of PDR with a compass; a robot's heading comes from its start and its IMU).
void northAlign(double heading_from, const Eigen::Vector3d& d, const Eigen::Matrix3d& cov, Eigen::Vector3d* d_map,
                Eigen::Matrix3d* cov_map);

// The agent's local correction (thesis 4.4): tag positions in the map from its union graph of north-aligned entries,
// with `anchor` (the agent's start) fixed at anchor_position; a position-only least-squares problem (repeated
// entries of one edge simply add information). initial_guess may give positions (the agent's own dead reckoning);
// vertices not connected to the anchor are left out. Returns vertex -> position (m, map).
std::map<uint32_t, Eigen::Vector2d> drfidCorrectPositions(
    const DrfidGraph& graph, uint32_t anchor, const Eigen::Vector2d& anchor_position,
    const std::map<uint32_t, Eigen::Vector2d>& initial_guess = {});

}  // namespace rescue_slam
