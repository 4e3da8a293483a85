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
  drain();
  return true;
}

bool ElevationMapper::addAttitude(double t, double roll, double pitch) {
  if (!std::isfinite(t) || !std::isfinite(roll) || !std::isfinite(pitch)) {
    ++stats_.bad_input;
    return false;
  }
  if (!attitude_.empty() && t < attitude_.back().t) return false;
  attitude_.push_back({t, roll, pitch});
  while (attitude_.size() > 2 && attitude_.back().t - attitude_.front().t > 2.0 * o_.max_wait + 1.0)
    attitude_.pop_front();
  drain();
  return true;
}

ElevationMapper::ScanResult ElevationMapper::addScan(double t, const Eigen::Isometry3d& mount,
                                                     const std::vector<float>& in, double angle_min,
                                                     double angle_increment, double range_min, double range_max) {
  if (odom_.empty() || attitude_.empty()) {
    ++stats_.waiting;
    return ScanResult::WAITING;
  }
  if (!std::isfinite(t) || !std::isfinite(angle_min) || !std::isfinite(angle_increment) ||
      !mount.matrix().allFinite()) {
    ++stats_.bad_input;
    return ScanResult::BAD;
  }
  if (t <= last_scan_t_) {  // not newer than a scan already taken: it would go in at a pose of the past
    ++stats_.out_of_order;
    return ScanResult::BAD;
  }
  last_scan_t_ = t;
  queue_.push_back(QueuedScan{t, mount, in, angle_min, angle_increment, range_min, range_max});
  drain();
  return queue_.empty() || queue_.back().t != t ? ScanResult::INSERTED : ScanResult::QUEUED;
}

std::vector<ElevationMapper::ProcessedScan> ElevationMapper::takeProcessed() {
  std::vector<ProcessedScan> out;
  out.swap(processed_);
  return out;
}

void ElevationMapper::drain() {
  while (!queue_.empty()) {
    const QueuedScan& s = queue_.front();
    const bool ready = !odom_.empty() && odom_.back().t >= s.t && !attitude_.empty() && attitude_.back().t >= s.t;
    const bool late = queue_.back().t - s.t > o_.max_wait;
    if (!ready && !late) return;
    insert(s);  // late (max_wait passed): with what there is
    queue_.pop_front();
  }
}

void ElevationMapper::insert(const QueuedScan& s) {
  ProcessedScan out;
  out.t = s.t;
  // The odometry at the scan: interpolated between the samples around it (or the nearest one, late).
  Eigen::Vector3d pose;
  auto it = std::lower_bound(odom_.begin(), odom_.end(), s.t, [](const OdomSample& o, double v) { return o.t < v; });
  if (it != odom_.end() && it != odom_.begin() && it->t > s.t) {
    const OdomSample& a = *(it - 1);
    const OdomSample& b = *it;
    const double f = (s.t - a.t) / (b.t - a.t);
    pose.head<2>() = a.pose.head<2>() + f * (b.pose.head<2>() - a.pose.head<2>());
    pose.z() = a.pose.z() + f * std::remainder(b.pose.z() - a.pose.z(), 2.0 * M_PI);
  } else if (!nearestOdometry(s.t, o_.max_scan_age, &pose)) {  // the odometry stalled
    ++stats_.stale;
    out.result = ScanResult::STALE;
    processed_.push_back(out);
    return;
  }
  // The attitude of its time: the newest sample not after it (the IMU runs at 100 Hz).
  const Attitude* att = &attitude_.front();
  for (const Attitude& a : attitude_)
    if (a.t <= s.t + 1e-9) att = &a;
  if (!map_) {
    map_.reset(new ElevationMap(o_.map, pose.head<2>()));
    tracker_.reset(new Pose3DTracker(o_.tracker, Eigen::Vector3d(pose.x(), pose.y(), 0.0)));
    last_pose_ = pose;
    anchor_ = Anchor{s.t, pose, "start"};
  }
  const double delta = (pose.head<2>() - last_pose_.head<2>()).norm();
  const double turn = std::remainder(pose.z() - last_pose_.z(), 2.0 * M_PI);
  last_pose_ = pose;
  // REP 103 pitch is nose down; the tracker's phi climbs.
  tracker_->predict(delta, -att->pitch, pose.z());
  tracker_->setPlanarPosition(pose.x(), pose.y());
  if (o_.height_correction) stats_.corrections += tracker_->correctFromMap(*map_);
  map_->addMotion(delta, turn);
  const Eigen::Vector3d q = tracker_->position();
  base_.setIdentity();
  base_.translation() = q;
  base_.linear() =
      (Eigen::AngleAxisd(pose.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(att->pitch, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(att->roll, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  if (map_->recenterIfNear(q.x(), q.y(), o_.recenter_margin)) ++stats_.recentered;
  std::vector<float> ranges(s.ranges);
  for (float& r : ranges)
    if (!(r >= s.range_min && r <= s.range_max)) r = std::numeric_limits<float>::quiet_NaN();
  const auto st =
      map_->insertScan(base_ * s.mount, ranges, s.angle_min, s.angle_increment, tracker_->covariance()(2, 2));
  ++stats_.scans;
  stats_.beams_rejected += st.rejected;
  out.base = base_;
  out.covariance = tracker_->covariance();
  processed_.push_back(out);
}

bool ElevationMapper::nearestOdometry(double t, double max_gap, Eigen::Vector3d* pose) const {
  if (odom_.empty()) return false;
  auto it = std::lower_bound(odom_.begin(), odom_.end(), t, [](const OdomSample& s, double v) { return s.t < v; });
  if (it == odom_.end()) --it;
  if (it != odom_.begin() && std::abs((it - 1)->t - t) < std::abs(it->t - t)) --it;
  if (std::abs(it->t - t) > max_gap) return false;
  *pose = it->pose;
  return true;
}

bool ElevationMapper::anchor(const std::string& id, double t) {
  if (!map_) return false;
  Eigen::Vector3d at;
  if (!nearestOdometry(t, o_.anchor_max_gap, &at)) {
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
