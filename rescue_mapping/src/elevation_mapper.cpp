#include "rescue_mapping/elevation_mapper.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rescue_mapping {

ElevationMapper::ElevationMapper(const ElevationMapperOptions& options) : o_(options) {}

bool ElevationMapper::addOdometry(double t, const Eigen::Vector3d& pose) {
  if (!std::isfinite(t) || !pose.allFinite()) {
    ++stats_.bad_input;
    return false;
  }
  if (!odom_.empty() && t < odom_.back().t) return false;  // out of order
  odom_.push_back({t, pose});
  while (odom_.size() > 2 && odom_.back().t - odom_.front().t > o_.odometry_history) odom_.pop_front();
  return true;
}

bool ElevationMapper::setAttitude(double roll, double pitch) {
  if (!std::isfinite(roll) || !std::isfinite(pitch)) {
    ++stats_.bad_input;
    return false;
  }
  roll_ = roll, pitch_ = pitch;
  have_attitude_ = true;
  return true;
}

ElevationMapper::ScanResult ElevationMapper::addScan(double t, const Eigen::Isometry3d& mount,
                                                     const std::vector<float>& in, double angle_min,
                                                     double angle_increment, double range_min, double range_max) {
  if (odom_.empty() || !have_attitude_) {
    ++stats_.waiting;
    return ScanResult::WAITING;
  }
  if (!std::isfinite(angle_min) || !std::isfinite(angle_increment) || !mount.matrix().allFinite()) {
    ++stats_.bad_input;
    return ScanResult::BAD;
  }
  // The robot's pose at the scan: the last odometry sample; a scan far from it (odometry stalled) is skipped.
  const OdomSample& o = odom_.back();
  if (std::abs(t - o.t) > o_.max_scan_age) {
    ++stats_.stale;
    return ScanResult::STALE;
  }
  if (!map_) {
    map_.reset(new ElevationMap(o_.map, o.pose.head<2>()));
    tracker_.reset(new Pose3DTracker(o_.tracker, Eigen::Vector3d(o.pose.x(), o.pose.y(), 0.0)));
    last_pose_ = o.pose;
    anchor_ = Anchor{o.t, o.pose, "start"};
  }
  const double delta = (o.pose.head<2>() - last_pose_.head<2>()).norm();
  const double turn = std::remainder(o.pose.z() - last_pose_.z(), 2.0 * M_PI);
  last_pose_ = o.pose;
  // REP 103 pitch is nose down; the tracker's phi climbs.
  tracker_->predict(delta, -pitch_, o.pose.z());
  tracker_->setPlanarPosition(o.pose.x(), o.pose.y());
  if (o_.height_correction) stats_.corrections += tracker_->correctFromMap(*map_);
  map_->addMotion(delta, turn);
  const Eigen::Vector3d q = tracker_->position();
  base_.setIdentity();
  base_.translation() = q;
  base_.linear() = (Eigen::AngleAxisd(o.pose.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch_, Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(roll_, Eigen::Vector3d::UnitX())).toRotationMatrix();
  if (map_->recenterIfNear(q.x(), q.y(), o_.recenter_margin)) ++stats_.recentered;
  std::vector<float> ranges(in);
  for (float& r : ranges)
    if (!(r >= range_min && r <= range_max)) r = std::numeric_limits<float>::quiet_NaN();
  const auto st = map_->insertScan(base_ * mount, ranges, angle_min, angle_increment, tracker_->covariance()(2, 2));
  ++stats_.scans;
  stats_.beams_rejected += st.rejected;
  return ScanResult::INSERTED;
}

bool ElevationMapper::odomAt(double t, Eigen::Vector3d* pose) const {
  if (odom_.empty()) return false;
  auto it = std::lower_bound(odom_.begin(), odom_.end(), t, [](const OdomSample& s, double v) { return s.t < v; });
  if (it == odom_.end()) --it;
  if (it != odom_.begin() && std::abs((it - 1)->t - t) < std::abs(it->t - t)) --it;
  if (std::abs(it->t - t) > o_.anchor_max_gap) return false;
  *pose = it->pose;
  return true;
}

bool ElevationMapper::anchor(const std::string& id, double t) {
  if (!map_) return false;
  Eigen::Vector3d at;
  if (!odomAt(t, &at)) {
    ++stats_.anchors_unplaced;
    return false;
  }
  // The cells mapped since the previous read hang on that read; this read starts the next patch.
  patches_.push_back(cutPatch(*map_, map_->takeTouched(), anchor_.id, anchor_.pose));
  anchor_times_[anchor_.id] = anchor_.t;
  anchor_ = Anchor{t, at, id};
  ++stats_.anchors;
  return true;
}

ElevationMap ElevationMapper::mergeGlobal(const std::function<bool(double, Eigen::Vector3d*)>& corrected_at,
                                          GlobalElevationStats* stats) const {
  // The patch being built so far counts too (cut without clearing it).
  std::vector<ElevationPatch> patches = patches_;
  if (map_) patches.push_back(cutPatch(*map_, map_->touchedCells(), anchor_.id, anchor_.pose));
  auto times = anchor_times_;
  times[anchor_.id] = anchor_.t;
  std::map<std::string, Eigen::Vector3d> corrected;
  for (const auto& kv : times) {
    Eigen::Vector3d p;
    if (corrected_at(kv.second, &p)) corrected[kv.first] = p;
  }
  return mergePatches(patches, corrected, o_.map, stats);
}

}  // namespace rescue_mapping
