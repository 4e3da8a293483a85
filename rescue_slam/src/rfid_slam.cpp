#include "rescue_slam/rfid_slam.h"

#include <algorithm>
#include <cmath>

namespace rescue_slam {

void RfidEdgeEstimator::increment(double d, double alpha, const Eigen::Matrix2d& covariance) {
  filter_.predict(d, alpha, covariance);
}

void RfidEdgeEstimator::absoluteHeadingStep(double d, double heading, const Eigen::Matrix2d& covariance) {
  if (!heading_known_) {
    heading_known_ = true;
    heading_at_tag_ = heading;
  }
  // Headings relative to the one at the current tag, so that the edge is expressed in the tag's frame.
  filter_.predictAbsoluteHeading(d, wrapAngle(heading - heading_at_tag_), covariance);
}

std::optional<RfidEdgeEstimate> RfidEdgeEstimator::detection(const std::string& uid, double t) {
  if (current_.empty()) {
    current_ = uid;
    t_current_ = t;
    filter_.reset(Pose2D(), Eigen::Matrix3d::Zero());
    return std::nullopt;
  }
  // Standing on (or passing slowly over) the tag just closed: no zero-length self-edge.
  if (uid == current_ && filter_.distanceTravelled() < o_.rearm_distance) return std::nullopt;
  RfidEdgeEstimate e;
  e.from_uid = current_;
  e.to_uid = uid;
  e.displacement = Eigen::Vector3d(filter_.pose().x, filter_.pose().y, filter_.pose().theta);
  e.covariance = filter_.covariance();
  e.t_from = t_current_;
  e.t_to = t;
  if (heading_known_) heading_at_tag_ = wrapAngle(heading_at_tag_ + filter_.pose().theta);
  current_ = uid;
  t_current_ = t;
  filter_.reset(Pose2D(), Eigen::Matrix3d::Zero());
  return e;
}

void TimeAlignedEdgeEstimator::take(const std::string& uid, double t, std::vector<RfidEdgeEstimate>* out) {
  if (auto e = estimator_.detection(uid, t)) out->push_back(*e);
}

std::vector<RfidEdgeEstimate> TimeAlignedEdgeEstimator::detection(const std::string& uid, double t) {
  std::vector<RfidEdgeEstimate> out;
  if (max_wait_ <= 0.0) {  // alignment off: at the pose of the last increment, as it arrives
    take(uid, t, &out);
    return out;
  }
  if (t <= t_last_) {
    ++late_;
    take(uid, t, &out);
    return out;
  }
  auto at = std::upper_bound(waiting_.begin(), waiting_.end(), t,
                             [](double v, const std::pair<double, std::string>& w) { return v < w.first; });
  waiting_.insert(at, {t, uid});
  return out;
}

std::vector<RfidEdgeEstimate> TimeAlignedEdgeEstimator::increment(double t, double d, double alpha,
                                                                  const Eigen::Matrix2d& cov, bool absolute) {
  std::vector<RfidEdgeEstimate> out;
  const double t0 = t_last_;
  const bool interval = std::isfinite(t0) && t > t0;
  double done = 0.0;  // fraction of the increment already applied
  auto apply = [&](double upto) {
    const double part = upto - done;
    if (part <= 0.0) return;
    if (absolute) {
      const double h =
          std::isfinite(heading_last_) ? wrapAngle(heading_last_ + upto * wrapAngle(alpha - heading_last_)) : alpha;
      estimator_.absoluteHeadingStep(part * d, h, part * cov);
    } else {
      estimator_.increment(part * d, part * alpha, part * cov);
    }
    done = upto;
  };
  while (!waiting_.empty() && waiting_.front().first <= t) {
    // Without a known start of this increment (the first one), its reads come before all of it.
    const double w = interval ? std::clamp((waiting_.front().first - t0) / (t - t0), 0.0, 1.0) : 0.0;
    apply(w);
    take(waiting_.front().second, waiting_.front().first, &out);
    waiting_.pop_front();
  }
  apply(1.0);
  t_last_ = std::max(t_last_, t);
  heading_last_ = absolute ? alpha : std::numeric_limits<double>::quiet_NaN();
  return out;
}

std::vector<RfidEdgeEstimate> TimeAlignedEdgeEstimator::flush(double now) {
  std::vector<RfidEdgeEstimate> out;
  while (!waiting_.empty() && waiting_.front().first + max_wait_ < now) {
    take(waiting_.front().second, waiting_.front().first, &out);
    waiting_.pop_front();
  }
  return out;
}

std::vector<Eigen::Vector3d> interpolateTrajectory(const std::vector<Eigen::Vector3d>& x,
                                                   const std::vector<TrajectoryAnchor>& anchors_in,
                                                   InterpolationWeight weight) {
  std::vector<Eigen::Vector3d> y = x;
  if (anchors_in.empty() || x.empty()) return y;
  std::vector<TrajectoryAnchor> anchors = anchors_in;
  std::sort(anchors.begin(), anchors.end(),
            [](const TrajectoryAnchor& a, const TrajectoryAnchor& b) { return a.index < b.index; });
  auto offset = [&](const TrajectoryAnchor& a) {
    Eigen::Vector3d o = x[a.index] - a.corrected;
    o.z() = wrapAngle(o.z());
    return o;
  };
  // Arc length along the uncorrected trajectory, for the arc-length weights.
  std::vector<double> s(x.size(), 0.0);
  for (size_t k = 1; k < x.size(); ++k) s[k] = s[k - 1] + (x[k].head<2>() - x[k - 1].head<2>()).norm();
  size_t next = 0;
  for (size_t k = 0; k < x.size(); ++k) {
    while (next < anchors.size() && anchors[next].index < k) ++next;
    Eigen::Vector3d o;
    if (next == 0) {
      o = offset(anchors.front());  // before the first detection
    } else if (next == anchors.size()) {
      o = offset(anchors.back());  // after the last detection
    } else {
      const TrajectoryAnchor& a = anchors[next - 1];
      const TrajectoryAnchor& b = anchors[next];
      double w1, w2;  // w1 weighs a's offset: the distance to b (eq 4.45)
      if (weight == InterpolationWeight::EUCLIDEAN) {
        w1 = (b.corrected.head<2>() - x[k].head<2>()).norm();
        w2 = (a.corrected.head<2>() - x[k].head<2>()).norm();
      } else {
        w1 = s[b.index] - s[k];
        w2 = s[k] - s[a.index];
      }
      if (w1 + w2 <= 0.0) w1 = w2 = 1.0;
      const Eigen::Vector3d oa = offset(a), ob = offset(b);
      o = (w1 * oa + w2 * ob) / (w1 + w2);
      o.z() = wrapAngle(oa.z() + w2 / (w1 + w2) * wrapAngle(ob.z() - oa.z()));
    }
    y[k] = x[k] - o;
    y[k].z() = wrapAngle(y[k].z());
  }
  return y;
}

}  // namespace rescue_slam
