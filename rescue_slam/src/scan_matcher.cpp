#include "rescue_slam/scan_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "rescue_common/se2.h"

namespace rescue_slam {

using rescue_common::composeJacobianA;
using rescue_common::composeJacobianB;
using rescue_common::composePose;
using rescue_common::relativePose;

const char* toString(ScanMatchStatus status) {
  switch (status) {
    case ScanMatchStatus::FIRST_SCAN: return "first scan";
    case ScanMatchStatus::MATCHED: return "matched";
    case ScanMatchStatus::FAR_READINGS: return "too many far readings";
    case ScanMatchStatus::TOO_FEW_POINTS: return "too few points";
    case ScanMatchStatus::POOR_MATCH: return "poor match";
  }
  return "?";
}

// --- LikelihoodField --------------------------------------------------------------------------------------------

void LikelihoodField::build(const std::vector<Eigen::Vector2d>& points, double cell_size, double sigma, double margin,
                            double join_distance) {
  cell_ = cell_size;
  data_.clear();
  width_ = height_ = 0;
  if (points.empty()) return;
  double minx = points[0].x(), maxx = minx, miny = points[0].y(), maxy = miny;
  for (const auto& p : points) {
    minx = std::min(minx, p.x());
    maxx = std::max(maxx, p.x());
    miny = std::min(miny, p.y());
    maxy = std::max(maxy, p.y());
  }
  const double reach = 3.0 * sigma;
  ox_ = minx - margin - reach;
  oy_ = miny - margin - reach;
  width_ = static_cast<int>(std::ceil((maxx - minx + 2 * (margin + reach)) / cell_)) + 1;
  height_ = static_cast<int>(std::ceil((maxy - miny + 2 * (margin + reach)) / cell_)) + 1;
  // Squared distance to the nearest segment, searched only within 3 sigma of each (cheaper than a full distance
  // transform for a few thousand segments), then turned into the Gaussian likelihood in one pass.
  const float far = static_cast<float>(reach * reach);
  data_.assign(static_cast<size_t>(width_) * height_, far);
  // Overlapping keyframes see the same walls: a segment starting in a cell that already starts one adds (almost)
  // nothing.
  std::vector<bool> seen(data_.size(), false);
  const double join2 = join_distance * join_distance;
  for (size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector2d& a = points[k];
    Eigen::Vector2d b = a;
    if (k + 1 < points.size() && (points[k + 1] - a).squaredNorm() < join2) b = points[k + 1];
    const int ai = static_cast<int>(std::floor((a.x() - ox_) / cell_)),
              aj = static_cast<int>(std::floor((a.y() - oy_) / cell_));
    const size_t own = static_cast<size_t>(std::clamp(aj, 0, height_ - 1)) * width_ + std::clamp(ai, 0, width_ - 1);
    if (seen[own]) continue;
    seen[own] = true;
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const int i0 = std::max(0, static_cast<int>(std::floor((std::min(a.x(), b.x()) - reach - ox_) / cell_)));
    const int i1 = std::min(width_ - 1, static_cast<int>(std::floor((std::max(a.x(), b.x()) + reach - ox_) / cell_)));
    const int j0 = std::max(0, static_cast<int>(std::floor((std::min(a.y(), b.y()) - reach - oy_) / cell_)));
    const int j1 = std::min(height_ - 1, static_cast<int>(std::floor((std::max(a.y(), b.y()) + reach - oy_) / cell_)));
    for (int j = j0; j <= j1; ++j) {
      const double cy = oy_ + (j + 0.5) * cell_ - a.y();
      float* row = &data_[static_cast<size_t>(j) * width_];
      for (int i = i0; i <= i1; ++i) {
        const double cx = ox_ + (i + 0.5) * cell_ - a.x();
        double t = len2 > 0.0 ? (cx * ab.x() + cy * ab.y()) / len2 : 0.0;
        t = std::clamp(t, 0.0, 1.0);
        const double dx = cx - t * ab.x(), dy = cy - t * ab.y();
        const float d2 = static_cast<float>(dx * dx + dy * dy);
        if (d2 < row[i]) row[i] = d2;
      }
    }
  }
  const float inv = static_cast<float>(-0.5 / (sigma * sigma));
  for (float& c : data_) c = c >= far ? 0.0f : std::exp(c * inv);
}

float LikelihoodField::cellValue(double x, double y) const {
  const int i = static_cast<int>(std::floor((x - ox_) / cell_)), j = static_cast<int>(std::floor((y - oy_) / cell_));
  if (i < 0 || j < 0 || i >= width_ || j >= height_) return 0.0f;
  return data_[static_cast<size_t>(j) * width_ + i];
}

double LikelihoodField::value(const Eigen::Vector2d& p, Eigen::Vector2d* gradient) const {
  const double u = (p.x() - ox_) / cell_ - 0.5, v = (p.y() - oy_) / cell_ - 0.5;
  const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
  if (i < 0 || j < 0 || i + 1 >= width_ || j + 1 >= height_) {
    if (gradient) gradient->setZero();
    return 0.0;
  }
  const double fx = u - i, fy = v - j;
  const size_t k = static_cast<size_t>(j) * width_ + i;
  const double v00 = data_[k], v10 = data_[k + 1], v01 = data_[k + width_], v11 = data_[k + width_ + 1];
  if (gradient) {
    gradient->x() = ((v10 - v00) * (1 - fy) + (v11 - v01) * fy) / cell_;
    gradient->y() = ((v01 - v00) * (1 - fx) + (v11 - v10) * fx) / cell_;
  }
  return (v00 * (1 - fx) + v10 * fx) * (1 - fy) + (v01 * (1 - fx) + v11 * fx) * fy;
}

// --- ScanMatcher ------------------------------------------------------------------------------------------------

ScanMatcher::ScanMatcher(const ScanMatcherOptions& options, const Pose2D& start) : o_(options), pose_(start) {}

std::vector<Eigen::Vector2d> ScanMatcher::scanPoints(const LaserScan2D& scan, double* far_fraction) const {
  std::vector<Eigen::Vector2d> out;
  out.reserve(scan.ranges.size());
  const double limit = std::min(scan.range_max > 0 ? scan.range_max : o_.max_usable_range, o_.max_usable_range);
  const double c = std::cos(o_.laser_pose.z()), s = std::sin(o_.laser_pose.z());
  size_t far = 0;
  Eigen::Vector2d last(std::numeric_limits<double>::infinity(), 0.0);
  const double spacing2 = o_.point_spacing * o_.point_spacing;
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r >= limit || r >= scan.range_max - 1e-3) {
      ++far;
      continue;
    }
    if (r < scan.range_min || r <= 0.0) continue;
    const double a = scan.angle_min + i * scan.angle_increment;
    const double lx = r * std::cos(a), ly = r * std::sin(a);
    const Eigen::Vector2d p(o_.laser_pose.x() + c * lx - s * ly, o_.laser_pose.y() + s * lx + c * ly);
    if ((p - last).squaredNorm() < spacing2) continue;  // subsample: nearby readings add cost, not information
    out.push_back(p);
    last = p;
  }
  if (far_fraction) *far_fraction = scan.ranges.empty() ? 1.0 : static_cast<double>(far) / scan.ranges.size();
  return out;
}

std::vector<Eigen::Vector2d> ScanMatcher::localMapPoints() const {
  std::vector<Eigen::Vector2d> all;
  for (const auto& k : keyframes_) all.insert(all.end(), k.points.begin(), k.points.end());
  for (size_t i : revisit_set_) all.insert(all.end(), archive_[i].points.begin(), archive_[i].points.end());
  return all;
}

void ScanMatcher::selectRevisits(const Eigen::Vector3d& pose) {
  std::vector<size_t> chosen;
  if (o_.revisit_radius > 0.0 && o_.revisit_keyframes > 0) {
    // Only keyframes older than the current window: the window already holds the recent ones.
    const double oldest_recent = keyframes_.empty() ? 1e300 : keyframes_.front().stamp_index;
    std::vector<std::pair<double, size_t>> near;
    const double r2 = o_.revisit_radius * o_.revisit_radius;
    for (size_t i = 0; i < archive_.size(); ++i) {
      if (archive_[i].stamp_index >= oldest_recent) continue;
      const double d2 = (archive_[i].pose.head<2>() - pose.head<2>()).squaredNorm();
      if (d2 <= r2) near.emplace_back(d2, i);
    }
    std::sort(near.begin(), near.end());
    for (size_t k = 0; k < near.size() && static_cast<int>(k) < o_.revisit_keyframes; ++k)
      chosen.push_back(near[k].second);
    std::sort(chosen.begin(), chosen.end());
  }
  if (chosen != revisit_set_) {
    revisit_set_ = std::move(chosen);
    fields_stale_ = true;
  }
}

void ScanMatcher::addKeyframe(const Eigen::Vector3d& pose, const std::vector<Eigen::Vector2d>& base_points) {
  Keyframe k;
  k.pose = pose;
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  k.points.reserve(base_points.size());
  for (const auto& p : base_points)
    k.points.emplace_back(pose.x() + c * p.x() - s * p.y(), pose.y() + s * p.x() + c * p.y());
  k.stamp_index = static_cast<double>(archived_upto_++);
  if (o_.revisit_radius > 0.0 &&
      (archive_.empty() || (archive_.back().pose.head<2>() - pose.head<2>()).norm() >= o_.archive_spacing))
    archive_.push_back(k);
  keyframes_.push_back(std::move(k));
  while (static_cast<int>(keyframes_.size()) > std::max(1, o_.local_map_scans)) keyframes_.pop_front();
  // The revisit set changes only here, so the fields are rebuilt once per keyframe.
  selectRevisits(pose);
  fields_stale_ = true;
}

void ScanMatcher::rebuildFields() {
  const auto points = localMapPoints();
  fine_.build(points, o_.cell_size, o_.hit_sigma, o_.search_xy, o_.join_distance);
  coarse_.build(points, o_.coarse_cell_size, o_.coarse_hit_sigma, o_.search_xy, o_.join_distance);
  fields_stale_ = false;
}

Eigen::Vector3d ScanMatcher::search(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points,
                                    const Eigen::Vector3d& centre, double theta_window) const {
  const int nt = std::max(0, static_cast<int>(std::floor(theta_window / o_.search_step_theta)));
  const int nxy = std::max(0, static_cast<int>(std::floor(o_.search_xy / o_.coarse_cell_size)));
  double best = -1.0;
  Eigen::Vector3d best_pose = centre;
  std::vector<Eigen::Vector2d> rotated(points.size());
  for (int it = -nt; it <= nt; ++it) {
    const double th = centre.z() + it * o_.search_step_theta;
    const double c = std::cos(th), s = std::sin(th);
    for (size_t k = 0; k < points.size(); ++k)
      rotated[k] = Eigen::Vector2d(centre.x() + c * points[k].x() - s * points[k].y(),
                                   centre.y() + s * points[k].x() + c * points[k].y());
    for (int iy = -nxy; iy <= nxy; ++iy) {
      const double dy = iy * o_.coarse_cell_size;
      for (int ix = -nxy; ix <= nxy; ++ix) {
        const double dx = ix * o_.coarse_cell_size;
        double score = 0.0;
        for (const auto& q : rotated) score += field.cellValue(q.x() + dx, q.y() + dy);
        // Ties (symmetric corridors) go to the pose nearest the prediction.
        score -= 1e-3 * (std::abs(ix) + std::abs(iy) + std::abs(it));
        if (score > best) {
          best = score;
          best_pose = Eigen::Vector3d(centre.x() + dx, centre.y() + dy, th);
        }
      }
    }
  }
  return best_pose;
}

double pointGroupInflation(const std::vector<Eigen::Vector2d>& points, double length) {
  if (!(length > 0.0) || points.empty()) return 1.0;
  std::vector<std::pair<int64_t, int64_t>> cells;
  cells.reserve(points.size());
  for (const auto& p : points)
    cells.emplace_back(static_cast<int64_t>(std::floor(p.x() / length)),
                       static_cast<int64_t>(std::floor(p.y() / length)));
  std::sort(cells.begin(), cells.end());
  const size_t groups = std::unique(cells.begin(), cells.end()) - cells.begin();
  return static_cast<double>(points.size()) / static_cast<double>(std::max<size_t>(groups, 1));
}

double ScanMatcher::refine(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points,
                           Eigen::Vector3d* pose, Eigen::Matrix3d* hessian, double* residual_variance) const {
  Eigen::Vector3d x = *pose;
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  double mean = 0.0, rss = 0.0;
  for (int iter = 0; iter <= o_.gauss_newton_iterations; ++iter) {
    const double c = std::cos(x.z()), s = std::sin(x.z());
    h.setZero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    double sum = 0.0;
    rss = 0.0;
    for (const auto& p : points) {
      const Eigen::Vector2d q(x.x() + c * p.x() - s * p.y(), x.y() + s * p.x() + c * p.y());
      Eigen::Vector2d grad;
      const double m = field.value(q, &grad);
      sum += m;
      const double r = 1.0 - m;
      rss += r * r;
      // d r / d (x, y, theta) = -grad . [I | dq/dtheta]
      const Eigen::Vector3d j(-grad.x(), -grad.y(),
                              -(grad.x() * (-s * p.x() - c * p.y()) + grad.y() * (c * p.x() - s * p.y())));
      h.noalias() += j * j.transpose();
      g.noalias() += j * r;
    }
    mean = points.empty() ? 0.0 : sum / points.size();
    if (iter == o_.gauss_newton_iterations) break;
    // A little Levenberg damping keeps steps sane where the field is flat.
    Eigen::Matrix3d hd = h;
    hd.diagonal() *= 1.0 + 1e-3;
    hd.diagonal().array() += 1e-9;
    const Eigen::Vector3d dx = -hd.ldlt().solve(g);
    if (!dx.allFinite()) break;
    Eigen::Vector3d step = dx;
    // Keep a step inside the field's basin: at most one sigma in position, 2 degrees in heading.
    const double lim_xy = 3.0 * o_.cell_size, lim_th = 0.035;
    const double sxy = std::hypot(step.x(), step.y());
    if (sxy > lim_xy) step.head<2>() *= lim_xy / sxy;
    step.z() = std::clamp(step.z(), -lim_th, lim_th);
    x += step;
    x.z() = wrapAngle(x.z());
    if (step.head<2>().norm() < 1e-4 && std::abs(step.z()) < 1e-5) {
      // Converged: one more pass at the final pose for its Hessian and score.
      iter = o_.gauss_newton_iterations - 1;
    }
  }
  *pose = x;
  if (hessian) *hessian = h;
  if (residual_variance) *residual_variance = points.size() > 3 ? rss / (points.size() - 3) : 1.0;
  return mean;
}

void ScanMatcher::correctHeading(const HeadingObservation& heading, ScanMatchResult* res) {
  const double r = heading.variance;
  if (!std::isfinite(heading.heading) || !std::isfinite(r) || r <= 0.0) return;
  const double p = covariance_(2, 2);
  const double innovation = wrapAngle(heading.heading - pose_.theta);
  if (std::abs(innovation) > o_.absolute_heading_gate_sigmas * std::sqrt(p + r)) {
    res->heading_rejected = true;
    return;
  }
  // The absolute headings of consecutive scans share almost all their error (a filter's output at 10 Hz), so taking
  // each as an independent measurement would shrink the pose's heading variance towards zero. Each is taken only
  // so far as it brings that variance down to its own: with the measurement variance r_eff = p r / (p - r) the
  // posterior variance is exactly r (a heading already known better than the source is left alone).
  if (p <= r) return;
  const double r_eff = p * r / (p - r);
  const Eigen::Vector3d gain = covariance_.col(2) / (p + r_eff);
  Eigen::Vector3d x(pose_.x, pose_.y, pose_.theta);
  x += gain * innovation;
  covariance_ -= gain * covariance_.row(2);
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
  pose_ = Pose2D{x.x(), x.y(), wrapAngle(x.z())};
  res->heading_used = true;
  res->heading_correction = gain.z() * innovation;
}

ScanMatchResult ScanMatcher::update(const LaserScan2D& scan, const Eigen::Vector3d& odometry_increment,
                                    const Eigen::Matrix3d& odometry_increment_covariance,
                                    const HeadingObservation* heading) {
  ScanMatchResult res;
  const Eigen::Vector3d prev(pose_.x, pose_.y, pose_.theta);
  const std::vector<Eigen::Vector2d> pts = scanPoints(scan, &res.far_fraction);
  res.points = static_cast<int>(pts.size());

  const Eigen::Vector3d predicted = composePose(prev, odometry_increment);
  const Eigen::Matrix3d jb = composeJacobianB(prev);
  // Covariance of the prediction relative to the previous pose, in the matcher's frame.
  Eigen::Matrix3d cov_pred = jb * odometry_increment_covariance * jb.transpose();
  Eigen::Vector3d fused = predicted;
  Eigen::Matrix3d cov_fused = cov_pred;

  if (keyframes_.empty()) {
    res.status = ScanMatchStatus::FIRST_SCAN;
  } else if (res.far_fraction > o_.max_far_fraction) {
    res.status = ScanMatchStatus::FAR_READINGS;
  } else if (res.points < o_.min_points) {
    res.status = ScanMatchStatus::TOO_FEW_POINTS;
  } else {
    if (fields_stale_) rebuildFields();
    const double window = o_.search_theta + o_.search_theta_per_turn * std::abs(odometry_increment.z());
    Eigen::Vector3d k = search(coarse_, pts, predicted, window);
    refine(coarse_, pts, &k, nullptr, nullptr);
    Eigen::Matrix3d h;
    double sigma2 = 1.0;
    res.score = refine(fine_, pts, &k, &h, &sigma2);
    if (res.score < o_.retry_score && o_.search_theta_wide > window) {
      Eigen::Vector3d k2 = search(coarse_, pts, predicted, o_.search_theta_wide);
      refine(coarse_, pts, &k2, nullptr, nullptr);
      Eigen::Matrix3d h2;
      double sigma2b = 1.0;
      const double score2 = refine(fine_, pts, &k2, &h2, &sigma2b);
      if (score2 > res.score) {
        k = k2;
        h = h2;
        sigma2 = sigma2b;
        res.score = score2;
        res.wide_search = true;
      }
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(h.topLeftCorner<2, 2>());
    if (res.score < o_.min_score || eig.eigenvalues()(0) < o_.min_hessian_eigenvalue || !k.allFinite()) {
      res.status = ScanMatchStatus::POOR_MATCH;
    } else {
      res.status = ScanMatchStatus::MATCHED;
      Eigen::Matrix3d cov_k = o_.match_covariance_scale * pointGroupInflation(pts, o_.residual_correlation_length) *
                              sigma2 * (h + 1e-9 * Eigen::Matrix3d::Identity()).inverse();
      cov_k(0, 0) += o_.match_sigma_xy_floor * o_.match_sigma_xy_floor;
      cov_k(1, 1) += o_.match_sigma_xy_floor * o_.match_sigma_xy_floor;
      cov_k(2, 2) += o_.match_sigma_theta_floor * o_.match_sigma_theta_floor;
      k.z() = predicted.z() + wrapAngle(k.z() - predicted.z());  // fuse angles on the same branch
      // Eqs 3.8, 3.9: information-weighted mean of odometry prediction and match.
      const Eigen::Matrix3d info_pred = (cov_pred + 1e-12 * Eigen::Matrix3d::Identity()).inverse();
      const Eigen::Matrix3d info_k = cov_k.inverse();
      cov_fused = (info_pred + info_k).inverse();
      fused = cov_fused * (info_pred * predicted + info_k * k);
      fused.z() = wrapAngle(fused.z());
      res.match_correction = k - predicted;
      res.match_correction.z() = wrapAngle(res.match_correction.z());
    }
  }

  res.increment = relativePose(prev, fused);
  res.increment_covariance = jb.transpose() * cov_fused * jb;
  const Eigen::Matrix3d ja = composeJacobianA(prev, res.increment);
  covariance_ = ja * covariance_ * ja.transpose() + jb * res.increment_covariance * jb.transpose();
  pose_ = Pose2D{fused.x(), fused.y(), fused.z()};
  if (heading) {
    correctHeading(*heading, &res);
    // The increment carries the correction (its consumers, the RFID edge estimator, see the same track); its
    // covariance stays the match's.
    fused = Eigen::Vector3d(pose_.x, pose_.y, pose_.theta);
    res.increment = relativePose(prev, fused);
  }
  res.pose = pose_;
  res.covariance = covariance_;

  bool add = keyframes_.empty();
  if (!add) {
    const Eigen::Vector3d d = relativePose(keyframes_.back().pose, fused);
    add = d.head<2>().norm() >= o_.keyframe_distance || std::abs(d.z()) >= o_.keyframe_angle;
  }
  if (add && res.points >= o_.min_points) {
    addKeyframe(fused, pts);
    res.keyframe = true;
  }
  return res;
}

}  // namespace rescue_slam
