// RFID-SLAM building blocks (thesis 4.3): the per-agent edge estimator that integrates pose-tracking increments
// between tag detections (SPEC 3.6), and the interpolation of an agent's trajectory onto its corrected tags
// (eq 4.45, SPEC 3.11). ROS-free.
#pragma once

#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rescue_slam/dead_reckoning.h"

namespace rescue_slam {

struct RfidEdgeEstimate {
  std::string from_uid, to_uid;
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();  // pose of to_uid in the frame of from_uid (m, m, rad)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double t_from = 0.0, t_to = 0.0;  // s
};

struct RfidEdgeEstimatorOptions {
  double rearm_distance = 0.4;  // m of travel before the tag last closed may close an edge again (2 d_M, robot)
  double max_read_wait = 1.0;   // s a tag read waits for the increment that covers its time (TimeAlignedEdgeEstimator);
                                // 0: no waiting, the edge ends at the last increment received
};

// Integrates (d, alpha) increments from the last tag; a detection of another tag (or of the same one after
// rearm_distance of travel: a loop back to it) closes the edge and restarts the filter at the new tag.
class RfidEdgeEstimator {
 public:
  explicit RfidEdgeEstimator(const RfidEdgeEstimatorOptions& options = RfidEdgeEstimatorOptions()) : o_(options) {}
  void increment(double d, double alpha, const Eigen::Matrix2d& covariance);
  void absoluteHeadingStep(double d, double heading, const Eigen::Matrix2d& covariance);
  // A tag read at time t. Returns the closed edge, or nothing (first tag, or a re-read of the current one).
  std::optional<RfidEdgeEstimate> detection(const std::string& uid, double t);
  const std::string& currentTag() const { return current_; }

 private:
  RfidEdgeEstimatorOptions o_;
  KalmanDeadReckoning filter_;
  std::string current_;
  double t_current_ = 0.0;
  bool heading_known_ = false;
  double heading_at_tag_ = 0.0;  // absolute heading at the current tag, for absolute-heading trackers
};

// RfidEdgeEstimator fed by time: each tag read is placed at its time within the stream of increments (each ends
// at its stamp and starts at the previous one's), so that an edge ends at the read and not at whichever increment
// happened to arrive last (a scan matcher's keyframes come every few cm, a responder's steps every half second). A
// read waits for the increment that covers its time; the increment is split there in proportion to time (distance,
// heading change and covariance alike; an absolute heading interpolated). A read older than the last increment is
// taken at once (at the pose now: it came late); one that waited max_read_wait without an increment (the agent
// stands) is taken by flush(). With max_read_wait 0 every read is taken at once (for trackers whose increments come
// so far apart that the tag would be out of reach before the edge is out: a responder's steps, for DRFID's write).
class TimeAlignedEdgeEstimator {
 public:
  explicit TimeAlignedEdgeEstimator(const RfidEdgeEstimatorOptions& options = RfidEdgeEstimatorOptions())
      : estimator_(options), max_wait_(options.max_read_wait) {}
  // The chain's first node (the agent's start), at once.
  void start(const std::string& uid, double t) { estimator_.detection(uid, t); }
  // An increment that ends at t. Returns the edges closed by the reads it covered.
  std::vector<RfidEdgeEstimate> increment(double t, double d, double alpha, const Eigen::Matrix2d& covariance,
                                          bool absolute_heading = false);
  // A tag read at time t. Returns the edge it closed if it was taken at once.
  std::vector<RfidEdgeEstimate> detection(const std::string& uid, double t);
  // Takes the reads that have waited longer than max_read_wait at `now`.
  std::vector<RfidEdgeEstimate> flush(double now);
  size_t waiting() const { return waiting_.size(); }
  unsigned long lateReads() const { return late_; }
  const RfidEdgeEstimator& estimator() const { return estimator_; }

 private:
  void take(const std::string& uid, double t, std::vector<RfidEdgeEstimate>* out);

  RfidEdgeEstimator estimator_;
  double max_wait_;
  double t_last_ = -std::numeric_limits<double>::infinity();        // end of the last increment
  double heading_last_ = std::numeric_limits<double>::quiet_NaN();  // its absolute heading, if absolute
  std::deque<std::pair<double, std::string>> waiting_;              // reads by time
  unsigned long late_ = 0;
};

// Eq 4.45: the poses of a trajectory between two tag detections are shifted by the weighted offsets (x - r) of the
// uncorrected (x) and corrected (r) poses at the two detections, the nearer detection weighing more; before the
// first and after the last detection the single nearest offset applies.
struct TrajectoryAnchor {
  size_t index;               // index into the trajectory of the pose at the detection
  Eigen::Vector3d corrected;  // r: the tag's corrected pose (x, y, theta)
};
enum class InterpolationWeight { EUCLIDEAN, ARC_LENGTH };
std::vector<Eigen::Vector3d> interpolateTrajectory(const std::vector<Eigen::Vector3d>& trajectory,
                                                   const std::vector<TrajectoryAnchor>& anchors,
                                                   InterpolationWeight weight = InterpolationWeight::EUCLIDEAN);

}  // namespace rescue_slam
