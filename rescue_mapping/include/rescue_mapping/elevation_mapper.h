// The elevation-mapping pipeline of a robot with a tilted laser (thesis 5.3), apart from ROS: planar odometry and
// the IMU's attitude in, each tilted scan placed at the 3D pose of rescue_mapping::Pose3DTracker (height from the
// distance driven and the pitch, eqs 5.19-5.25, corrected by the map under the robot) and inserted into the rolling
// ElevationMap. A scan waits until odometry and attitude have reached its stamp (they come through other drivers and
// estimators, later than the laser), so that it goes in at the pose of its own time whatever the delays; the cells
// mapped between two RFID reads become a patch anchored at the earlier read, for the global map re-placed along the
// station's corrected trajectory (global_elevation.h). The nodelet and bench/elevation_* run this same class. ROS-free:
// Eigen only.
#pragma once

#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "rescue_mapping/elevation_map.h"
#include "rescue_mapping/global_elevation.h"
#include "rescue_mapping/pose3d_tracker.h"

namespace rescue_mapping {

struct ElevationMapperOptions {
  ElevationMapOptions map;
  Pose3DTrackerOptions tracker;
  bool height_correction = true;    // fuse the ground under the robot into its height (thesis 5.3.5, eq 5.10)
  double recenter_margin = 4.5;     // m from the border at which the map rolls
  double max_scan_age = 0.5;        // s: a scan further than this from the nearest odometry sample is skipped
  double max_wait = 1.0;            // s (stamps): a scan waits at most this long for odometry and attitude
  double odometry_history = 900.0;  // s of odometry kept to place RFID reads
  double anchor_max_gap = 1.0;      // s: an RFID read further than this from any odometry sample is not placed
};

struct ElevationMapperStats {
  unsigned long scans = 0, beams_rejected = 0, waiting = 0, stale = 0, bad_input = 0, out_of_order = 0, corrections = 0,
                recentered = 0, anchors = 0, anchors_unplaced = 0;
};

class ElevationMapper {
 public:
  explicit ElevationMapper(const ElevationMapperOptions& options = ElevationMapperOptions());

  // The robot's planar pose (x, y, yaw) in its odometry frame at time t (s). Dropped (false) if not finite or older
  // than the last sample.
  bool addOdometry(double t, const Eigen::Vector3d& pose);
  // The IMU's attitude at time t (REP 103: roll > 0 left side up, pitch > 0 nose down), rad. False if not finite
  // or older than the last sample.
  bool addAttitude(double t, double roll, double pitch);

  enum class ScanResult { QUEUED, INSERTED, WAITING, STALE, BAD };
  // A tilted scan at time t; mount: the laser in base_link; ranges in m (NaN, inf and readings outside
  // [range_min, range_max] are skipped). QUEUED until odometry and attitude reach t (it is inserted then, by this or
  // a later call: takeProcessed() tells); WAITING: dropped, no odometry or attitude at all yet; BAD: malformed.
  ScanResult addScan(double t, const Eigen::Isometry3d& mount, const std::vector<float>& ranges, double angle_min,
                     double angle_increment, double range_min, double range_max);
  // What became of the queued scans since the last call: INSERTED (at basePose, with the tracker's covariance) or
  // STALE (no odometry within max_scan_age of it after max_wait).
  struct ProcessedScan {
    double t = 0.0;
    ScanResult result = ScanResult::INSERTED;
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  };
  std::vector<ProcessedScan> takeProcessed();
  size_t queued() const { return queue_.size(); }

  // An RFID read of tag `id` at time t: the cells mapped since the previous read become a patch hanging on that
  // read; this read starts the next one. False if no odometry sample lies within anchor_max_gap of t.
  bool anchor(const std::string& id, double t);
  // The global map: every patch (and the one being built) re-placed at its anchor's corrected pose. corrected_at(t,
  // &pose) gives the corrected planar pose (map frame) of the robot at t, false where it is not known yet.
  ElevationMap mergeGlobal(const std::function<bool(double, Eigen::Vector3d*)>& corrected_at,
                           GlobalElevationStats* stats = nullptr) const;

  bool started() const { return map_ != nullptr; }
  const ElevationMap& map() const { return *map_; }  // only when started()
  ElevationMap& map() { return *map_; }
  const Pose3DTracker& tracker() const { return *tracker_; }
  // The base's 3D pose at the last inserted scan (odom frame) and the tracker's position covariance there.
  const Eigen::Isometry3d& basePose() const { return base_; }
  double lastOdometryTime() const { return odom_.empty() ? 0.0 : odom_.back().t; }
  const ElevationMapperStats& stats() const { return stats_; }
  size_t patches() const { return patches_.size(); }
  const ElevationMapperOptions& options() const { return o_; }

 private:
  struct OdomSample {
    double t;
    Eigen::Vector3d pose;
  };
  struct Anchor {
    double t = 0.0;
    Eigen::Vector3d pose = Eigen::Vector3d::Zero();  // odom frame
    std::string id = "start";
  };
  bool nearestOdometry(double t, double max_gap, Eigen::Vector3d* pose) const;
  struct QueuedScan {
    double t;
    Eigen::Isometry3d mount;
    std::vector<float> ranges;
    double angle_min, angle_increment, range_min, range_max;
  };
  void drain();  // inserts the queued scans whose time has come
  void insert(const QueuedScan& s);

  ElevationMapperOptions o_;
  std::unique_ptr<ElevationMap> map_;
  std::unique_ptr<Pose3DTracker> tracker_;
  std::deque<OdomSample> odom_;
  Eigen::Vector3d last_pose_ = Eigen::Vector3d::Zero();
  struct Attitude {
    double t, roll, pitch;
  };
  std::deque<Attitude> attitude_;
  std::deque<QueuedScan> queue_;
  double last_scan_t_ = -std::numeric_limits<double>::infinity();
  std::vector<ProcessedScan> processed_;
  Eigen::Isometry3d base_ = Eigen::Isometry3d::Identity();
  Anchor anchor_;
  std::vector<ElevationPatch> patches_;
  std::map<std::string, double> anchor_times_;
  ElevationMapperStats stats_;
};

}  // namespace rescue_mapping
