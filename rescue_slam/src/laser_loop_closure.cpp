#include "rescue_slam/laser_loop_closure.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "rescue_common/se2.h"

namespace rescue_slam {

namespace {

using rescue_common::composeJacobianA;
using rescue_common::composeJacobianB;
using rescue_common::composePose;
using rescue_common::relativePose;
using rescue_common::wrapAngle;

ScanMatcherOptions pointOptions(const LaserLoopClosureOptions& o) {
  ScanMatcherOptions m;
  m.max_usable_range = o.max_usable_range;
  m.point_spacing = o.point_spacing;
  m.laser_pose = o.laser_pose;
  return m;
}

// The scan matcher's fine search and refinement, with the loop closer's window and cells.
ScanMatcherOptions fineSearchOptions(const LaserLoopClosureOptions& o) {
  ScanMatcherOptions m = pointOptions(o);
  m.coarse_cell_size = o.fine_cell;
  m.search_xy = o.coarse_cell;
  m.search_step_theta = o.search_step_theta / 4.0;
  m.cell_size = o.fine_cell;  // bounds the Gauss-Newton step
  return m;
}

// Correlative search over a grid of poses around centre (ScanMatcher::search's loop, which returns the best pose only;
// the ambiguity test needs the runner-up as well) (+-xy in steps of the field's coarse cell, +-theta in
// theta_step): the best pose, its score (sum of cell values at the points) and the best score of the poses at least
// apart_xy or apart_theta from it (the runner-up: a second basin).
Eigen::Vector3d correlativeSearch(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points,
                                  const Eigen::Vector3d& centre, double xy, double cell, double theta,
                                  double theta_step, double apart_xy, double apart_theta, double* best_score,
                                  double* runner_up) {
  const int nt = std::max(0, static_cast<int>(std::floor(theta / theta_step)));
  const int nxy = std::max(0, static_cast<int>(std::floor(xy / cell)));
  const int side = 2 * nxy + 1;
  std::vector<float> scores(static_cast<size_t>(2 * nt + 1) * side * side);
  std::vector<Eigen::Vector2d> rotated(points.size());
  double best = -1.0;
  int bt = 0, bx = 0, by = 0;
  for (int it = -nt; it <= nt; ++it) {
    const double th = centre.z() + it * theta_step, c = std::cos(th), s = std::sin(th);
    for (size_t k = 0; k < points.size(); ++k)
      rotated[k] = Eigen::Vector2d(centre.x() + c * points[k].x() - s * points[k].y(),
                                   centre.y() + s * points[k].x() + c * points[k].y());
    for (int iy = -nxy; iy <= nxy; ++iy)
      for (int ix = -nxy; ix <= nxy; ++ix) {
        double sum = 0.0;
        for (const auto& q : rotated) sum += field.cellValue(q.x() + ix * cell, q.y() + iy * cell);
        scores[(static_cast<size_t>(it + nt) * side + (iy + nxy)) * side + (ix + nxy)] = static_cast<float>(sum);
        if (sum > best) best = sum, bt = it, bx = ix, by = iy;
      }
  }
  double second = 0.0;
  for (int it = -nt; it <= nt; ++it)
    for (int iy = -nxy; iy <= nxy; ++iy)
      for (int ix = -nxy; ix <= nxy; ++ix) {
        if (std::hypot(ix - bx, iy - by) * cell < apart_xy && std::abs(it - bt) * theta_step < apart_theta) continue;
        second =
            std::max<double>(second, scores[(static_cast<size_t>(it + nt) * side + (iy + nxy)) * side + (ix + nxy)]);
      }
  *best_score = best;
  *runner_up = second;
  return Eigen::Vector3d(centre.x() + bx * cell, centre.y() + by * cell, wrapAngle(centre.z() + bt * theta_step));
}

Eigen::Matrix3d loopInformation(const LaserLoopClosureOptions& o) {
  return Eigen::Vector3d(1.0 / (o.loop_sigma_xy * o.loop_sigma_xy), 1.0 / (o.loop_sigma_xy * o.loop_sigma_xy),
                         1.0 / (o.loop_sigma_theta * o.loop_sigma_theta))
      .asDiagonal();
}

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

LaserLoopCloser::LaserLoopCloser(const LaserLoopClosureOptions& options)
    : o_(options), points_(pointOptions(options)), fine_matcher_(fineSearchOptions(options)) {}

int LaserLoopCloser::addScan(const std::string& agent, double stamp, const Eigen::Vector3d& pose,
                             const Eigen::Matrix3d& increment_covariance, const LaserScan2D& scan,
                             const LaserPosePrior* prior) {
  ++stats_.scans;
  if (!pose.allFinite() || !increment_covariance.allFinite() || !std::isfinite(stamp) ||
      (prior && (!prior->pose.allFinite() || !prior->covariance.allFinite()))) {
    ++stats_.skipped_bad_pose;
    return -1;
  }
  AgentState& a = agents_[agent];
  bool due = !a.started;
  if (a.started) {
    // Compound the increment into the covariance since the agent's last keyframe (in that keyframe's frame).
    const Eigen::Vector3d inc = relativePose(a.last_pose, pose);
    const Eigen::Vector3d rel = relativePose(a.pose_at_keyframe, a.last_pose);
    const Eigen::Matrix3d ja = composeJacobianA(rel, inc), jb = composeJacobianB(rel);
    a.covariance_since_keyframe =
        ja * a.covariance_since_keyframe * ja.transpose() + jb * increment_covariance * jb.transpose();
    a.travelled += inc.head<2>().norm();
    const Eigen::Vector3d since = relativePose(a.pose_at_keyframe, pose);
    due = since.head<2>().norm() >= o_.keyframe_distance || std::abs(since.z()) >= o_.keyframe_angle;
  }
  a.last_pose = pose;
  if (!due) return -1;
  double far = 0.0;
  std::vector<Eigen::Vector2d> pts = points_.scanPoints(scan, &far);
  if (static_cast<int>(pts.size()) < o_.min_points) {
    // Not a keyframe: the next scan with enough points becomes one, the covariance keeps compounding.
    ++stats_.skipped_few_points;
    return -1;
  }
  LaserKeyframe k;
  k.agent = agent;
  k.stamp = stamp;
  k.odom_pose = pose;
  k.points = std::move(pts);
  k.travelled = a.travelled;
  k.index = static_cast<int>(a.keyframes.size());
  const int id = static_cast<int>(keyframes_.size());
  if (!a.started) {
    k.pose = prior ? prior->pose : pose;  // the agent's anchor (or its first prior)
  } else {
    const LaserKeyframe& prev = keyframes_[a.keyframes.back()];
    const Eigen::Vector3d z = relativePose(prev.odom_pose, pose);
    k.pose = prior ? prior->pose : composePose(prev.pose, z);
    PoseGraphEdge e;
    e.from = a.keyframes.back();
    e.to = id;
    e.measurement = z;
    Eigen::Matrix3d cov = a.covariance_since_keyframe;
    cov(0, 0) += o_.odometry_sigma_xy_floor * o_.odometry_sigma_xy_floor;
    cov(1, 1) += o_.odometry_sigma_xy_floor * o_.odometry_sigma_xy_floor;
    cov(2, 2) += o_.odometry_sigma_theta_floor * o_.odometry_sigma_theta_floor;
    e.information = cov.inverse();
    e.information = 0.5 * (e.information + e.information.transpose());
    odometry_edges_.push_back(e);
  }
  if (prior && (!a.started || a.travelled - a.prior_travelled >= o_.prior_spacing)) {
    PoseGraphEdge e;
    e.from = kWorld;
    e.to = id;
    e.measurement = prior->pose;
    e.information = prior->covariance.inverse();
    e.information = 0.5 * (e.information + e.information.transpose());
    prior_edges_.push_back(e);
    a.prior_travelled = a.travelled;
    a.has_priors = true;
  }
  a.started = true;
  a.pose_at_keyframe = pose;
  a.covariance_since_keyframe.setZero();
  a.keyframes.push_back(id);
  keyframes_.push_back(std::move(k));
  ++stats_.keyframes;
  findLoops(id);
  return id;
}

void LaserLoopCloser::findLoops(int id) {
  const LaserKeyframe& k = keyframes_[id];
  std::vector<std::pair<double, int>> near;
  const double r2 = o_.candidate_radius * o_.candidate_radius;
  for (int j = 0; j < id; ++j) {
    const LaserKeyframe& c = keyframes_[j];
    if (c.agent == k.agent && k.travelled - c.travelled < o_.min_loop_travel) continue;
    const double d2 = (c.pose.head<2>() - k.pose.head<2>()).squaredNorm();
    if (d2 < r2) near.emplace_back(d2, j);
  }
  stats_.candidates += static_cast<int>(near.size());
  std::sort(near.begin(), near.end());
  std::vector<int> tried;
  bool added = false;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& n : near) {
    if (static_cast<int>(tried.size()) >= o_.max_attempts) break;
    const LaserKeyframe& c = keyframes_[n.second];
    bool same_submap = false;
    for (int t : tried)
      same_submap |= keyframes_[t].agent == c.agent && std::abs(keyframes_[t].index - c.index) <= o_.submap_keyframes;
    if (same_submap) continue;
    tried.push_back(n.second);
    ++stats_.attempts;
    LaserLoopEdge edge;
    if (matchSubmap(n.second, id, &edge)) {
      loops_.push_back(edge);
      ++stats_.accepted;
      added = true;
    } else {
      ++stats_.rejected_score;
    }
  }
  stats_.seconds_matching += seconds(t0);
  if (added) optimize();
}

bool LaserLoopCloser::matchSubmap(int candidate, int id, LaserLoopEdge* edge) {
  const LaserKeyframe& c = keyframes_[candidate];
  const LaserKeyframe& k = keyframes_[id];
  const std::vector<int>& path = agents_.at(c.agent).keyframes;
  std::vector<Eigen::Vector2d> submap;
  const int lo = std::max(0, c.index - o_.submap_keyframes);
  const int hi = std::min(static_cast<int>(path.size()) - 1, c.index + o_.submap_keyframes);
  for (int i = lo; i <= hi; ++i) {
    const LaserKeyframe& m = keyframes_[path[i]];
    if (path[i] == id) continue;
    const Eigen::Vector3d rel = relativePose(c.pose, m.pose);
    const double cs = std::cos(rel.z()), sn = std::sin(rel.z());
    for (const auto& p : m.points)
      submap.emplace_back(rel.x() + cs * p.x() - sn * p.y(), rel.y() + sn * p.x() + cs * p.y());
  }
  if (static_cast<int>(submap.size()) < o_.min_points) return false;
  LikelihoodField coarse, fine;
  const double margin = o_.search_xy + 1.0;
  coarse.build(submap, o_.coarse_cell, o_.coarse_sigma, margin, 2.0 * o_.point_spacing);
  fine.build(submap, o_.fine_cell, o_.fine_sigma, margin, 2.0 * o_.point_spacing);
  const Eigen::Vector3d predicted = relativePose(c.pose, k.pose);
  double best = 0.0, runner_up = 0.0;
  Eigen::Vector3d x =
      correlativeSearch(coarse, k.points, predicted, o_.search_xy, o_.coarse_cell, o_.search_theta,
                        o_.search_step_theta, o_.ambiguity_distance, o_.ambiguity_angle, &best, &runner_up);
  const double ambiguity = best > 0.0 ? runner_up / best : 1.0;
  if (ambiguity > o_.max_ambiguity) return false;
  x = fine_matcher_.search(fine, k.points, x, o_.search_step_theta);
  Eigen::Matrix3d h;
  double residual_variance = 0.0;
  const double score = fine_matcher_.refine(fine, k.points, &x, &h, &residual_variance);
  if (!x.allFinite() || score < o_.min_score) return false;
  // The refinement may not leave the searched window (it would have found a basin the search did not check).
  const Eigen::Vector3d moved = relativePose(predicted, x);
  if (moved.head<2>().norm() > o_.search_xy + 2.0 * o_.coarse_cell || std::abs(moved.z()) > o_.search_theta + 0.05)
    return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(h);
  if (eig.eigenvalues().minCoeff() < o_.min_hessian_eigenvalue) return false;
  edge->from = candidate;
  edge->to = id;
  edge->measurement = x;
  edge->score = score;
  edge->ambiguity = ambiguity;
  const Eigen::Matrix3d cov = residual_variance * (h + 1e-9 * Eigen::Matrix3d::Identity()).inverse();
  edge->sigma_xy =
      std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov.topLeftCorner<2, 2>()).eigenvalues()(1));
  return true;
}

void LaserLoopCloser::addLoopEdge(int from, int to, const Eigen::Vector3d& measurement) {
  if (from < 0 || to < 0 || from >= static_cast<int>(keyframes_.size()) || to >= static_cast<int>(keyframes_.size()) ||
      from == to)
    return;
  LaserLoopEdge e;
  e.from = from;
  e.to = to;
  e.measurement = measurement;
  e.forced = true;
  loops_.push_back(e);
  ++stats_.accepted;
}

void LaserLoopCloser::optimizeOnce() {
  PoseGraph2D g;
  for (size_t i = 0; i < keyframes_.size(); ++i) g.vertices[static_cast<int>(i)] = keyframes_[i].pose;
  for (const auto& a : agents_)
    if (!a.second.keyframes.empty() && !a.second.has_priors) g.fixed.push_back(a.second.keyframes.front());
  g.edges = odometry_edges_;
  if (!prior_edges_.empty()) {
    g.vertices[kWorld] = Eigen::Vector3d::Zero();
    g.fixed.push_back(kWorld);
    g.edges.insert(g.edges.end(), prior_edges_.begin(), prior_edges_.end());
  }
  const Eigen::Matrix3d loop_information = loopInformation(o_);
  for (const auto& l : loops_) {
    PoseGraphEdge e;
    e.from = l.from;
    e.to = l.to;
    e.measurement = l.measurement;
    e.information = loop_information;
    e.huber_width = o_.huber_width;
    g.edges.push_back(e);
  }
  PoseGraphOptimizerOptions po;
  po.linear_initialization = false;  // a false loop edge would bend the linear solution: start from the estimate
  po.max_iterations = 50;
  PoseGraphOptimizer opt(po);
  const auto r = opt.optimize(&g);
  ++stats_.optimisations;
  if (!r.error.empty()) return;  // keep the previous estimate
  for (const auto& v : g.vertices)
    if (v.first != kWorld) keyframes_[v.first].pose = v.second;
}

int LaserLoopCloser::worstLoopAbove(double chi2) const {
  const Eigen::Matrix3d loop_information = loopInformation(o_);
  double worst = chi2;
  int worst_at = -1;
  for (size_t i = 0; i < loops_.size(); ++i) {
    const Eigen::Vector3d e =
        edgeError(keyframes_[loops_[i].from].pose, keyframes_[loops_[i].to].pose, loops_[i].measurement);
    const double c2 = e.dot(loop_information * e);
    if (c2 > worst) {
      worst = c2;
      worst_at = static_cast<int>(i);
    }
  }
  return worst_at;
}

void LaserLoopCloser::optimize() {
  const auto t0 = std::chrono::steady_clock::now();
  // Optimise, then drop the worst loop edge while any still disagrees with the rest of the graph.
  for (int round = 0; round < 20; ++round) {
    optimizeOnce();
    const int worst_at = worstLoopAbove(o_.max_loop_chi2);
    if (worst_at < 0) break;
    loops_.erase(loops_.begin() + worst_at);
    ++stats_.rejected_consistency;
  }
  stats_.seconds_optimising += seconds(t0);
}

void LaserLoopCloser::finish() {
  optimize();
  const auto t0 = std::chrono::steady_clock::now();
  for (int round = 0; round < o_.max_final_removals; ++round) {
    const int worst_at = worstLoopAbove(o_.final_loop_chi2);
    if (worst_at < 0) break;
    loops_.erase(loops_.begin() + worst_at);
    ++stats_.rejected_final;
    optimizeOnce();
  }
  stats_.seconds_optimising += seconds(t0);
}

Eigen::Vector3d LaserLoopCloser::correct(const std::string& agent, double stamp, const Eigen::Vector3d& pose) const {
  const auto it = agents_.find(agent);
  if (it == agents_.end() || it->second.keyframes.empty()) return pose;
  const std::vector<int>& ids = it->second.keyframes;
  // The last keyframe at or before stamp (the agent's keyframes are in stamp order).
  auto k =
      std::upper_bound(ids.begin(), ids.end(), stamp, [this](double t, int id) { return t < keyframes_[id].stamp; });
  const LaserKeyframe& kf = keyframes_[k == ids.begin() ? ids.front() : *(k - 1)];
  return composePose(kf.pose, relativePose(kf.odom_pose, pose));
}

}  // namespace rescue_slam
