// One agent of DRFID-SLAM (thesis 4.4, Algorithm 2): the read-merge-write state machine around a tag, the agent's
// union graph, the radio exchange and the local correction, apart from ROS (the nodelet only moves messages and
// calls the reader's services). A visit to a tag has three steps, so that the slow tag I/O happens outside any lock
// the caller holds:
//   beginVisit(uid)            -> what to read (only if an edge of this tag waits for its write)
//   afterRead(visit, bytes)    -> the image to write (our managed entry + what the tag lacks), or nothing
//   afterWrite(visit, ok)      -> on success, what the tag knew becomes ours (never before the tag knows ours)
// A failed read or write leaves the edge pending: it is tried again at the next read of the tag, and given up
// give_up_after seconds after the tag was reached. An edge whose tag was never written (given up, a foreign image, no
// reader) still joins the agent's own graph: its own measurement is never lost, only the tag does not carry it.
// ROS-free.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rescue_slam/drfid.h"

namespace rescue_slam {

struct DrfidAgentOptions {
  std::string agent;                                // the agent's name: its start is the vertex "start/<agent>"
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // the agent's start in the map (m, m, rad)
  int tag_memory_bytes = 256;                       // user memory per tag
  double give_up_after = 3.0;  // s after the tag was reached before a write that keeps failing is given up
  bool north_aligned = true;   // write edges in map axes (needed to join agents' edges and to correct)
  bool tag_memory = true;      // read and write the tags' memory; false: own edges go straight into the
                               // graph and only the radio shares them (to test or to spare the tags)
};

// An edge of the agent's own estimator: from its previous tag (or start) to the tag just reached.
struct DrfidOwnEdge {
  std::string from_uid, to_uid;
  double t_to = 0.0;                            // s, when the tag was reached
  Eigen::Vector3d d = Eigen::Vector3d::Zero();  // pose of to in the frame of from (m, m, rad)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

struct DrfidAgentStats {
  unsigned long writes = 0, rejected_images = 0, read_retries = 0, write_retries = 0, given_up = 0, radio_entries = 0,
                corrections = 0, foreign_skipped = 0;
  unsigned long kept_unwritten = 0;  // own edges in the agent's graph that no tag holds (given up, foreign, no reader)
  double last_shift = 0.0;           // m the last local correction moved the tag just written
};

class DrfidAgent {
 public:
  explicit DrfidAgent(const DrfidAgentOptions& options);

  // An own edge arrived: it waits until its tag has been read and written. Non-finite edges are refused (false).
  bool addEdge(const DrfidOwnEdge& edge);
  // The reader saw `uid` at time t. True if an edge of that tag waits (start a visit now). Edges of other tags
  // older than give_up_after are given up (kept in the agent's graph, unwritten); their tags are appended to
  // *given_up.
  bool detected(const std::string& uid, double t, std::vector<std::string>* given_up = nullptr);
  bool pending(const std::string& uid) const { return pending_.count(uid) != 0; }
  size_t pendingCount() const { return pending_.size(); }

  struct Visit {
    std::string uid;
    int read_length = 0;  // bytes to read from offset 0
    uint64_t token = 0;   // pairs the steps of one visit
  };
  // Nothing if no edge of uid waits, or a visit of uid is already under way.
  std::optional<Visit> beginVisit(const std::string& uid);
  // The read failed (ok false: retried at the next detection), or gave the tag's memory. Returns the bytes to
  // write, or nothing: a corrupt image (CRC) is ours to rewrite, any other invalid image (another system's data, an
  // image copied from another tag) is left alone and the edge kept unwritten; *why says which.
  std::optional<std::vector<uint8_t>> afterRead(const Visit& visit, bool ok, const std::vector<uint8_t>& memory,
                                                std::string* why);
  // The write's outcome. True if committed: the edge is done, the tag's entries joined the agent's graph, and the
  // local correction ran. False: the tag still holds its old image; the edge stays pending.
  bool afterWrite(const Visit& visit, bool ok);
  // Without tag memory (options().tag_memory false): the pending edge of uid goes into the graph as this agent's
  // managed entry, nothing read or written. True if there was one.
  bool commitWithoutTag(const std::string& uid);
  // Abandons a visit whose I/O could not even be attempted (no reader): the edge is kept unwritten.
  void abandon(const Visit& visit);

  // Entries heard by radio from an agent in range (union by key). Returns how many were new; non-finite ones are
  // skipped. uid_names maps keys to full UIDs the sender knew.
  size_t receive(const std::vector<DrfidEntry>& entries, const std::map<uint32_t, std::string>& uid_names);

  const DrfidGraph& graph() const { return graph_; }
  // The image written by the last committed visit.
  const DrfidTagImage& lastImage() const { return last_image_; }
  // Tag positions in the map from the union graph (the agent's start fixed), after the last correction.
  const std::map<uint32_t, Eigen::Vector2d>& corrected() const { return corrected_; }
  // A key's full UID if known, else "*XXXXXXXX" (known only by its key, from another agent's entry).
  std::string uidOf(uint32_t key) const;
  static uint32_t keyOf(const std::string& uid_or_placeholder);
  const DrfidAgentStats& stats() const { return stats_; }
  const DrfidAgentOptions& options() const { return o_; }

 private:
  void correct(uint32_t at_tag);
  void keepUnwritten(const std::string& uid);  // a pending edge given up on its tag: into the graph all the same
  void mergeOwn(const std::string& uid);       // the pending edge of uid into the graph, as a blank tag's visit

  DrfidAgentOptions o_;
  DrfidGraph graph_;
  std::map<std::string, DrfidOwnEdge> pending_;
  struct Underway {
    uint64_t token = 0;
    bool have_write = false;
    DrfidTagImage image;
    DrfidGraph merged;
  };
  std::map<std::string, Underway> underway_;
  uint64_t next_token_ = 1;
  std::map<uint32_t, Eigen::Vector3d> own_pose_;  // dead-reckoned pose at each own tag in the map (m, m, rad)
  std::map<uint32_t, std::string> uid_of_;
  std::map<uint32_t, Eigen::Vector2d> corrected_;
  DrfidTagImage last_image_;
  DrfidAgentStats stats_;
};

}  // namespace rescue_slam
