#include "rescue_explore/local_explorer.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace rescue_explore {

const char* explorerModeName(ExplorerStatus::Mode m) {
  switch (m) {
    case ExplorerStatus::WAITING: return "waiting for a grid";
    case ExplorerStatus::EXPLORING: return "exploring";
    case ExplorerStatus::GLOBAL_TASK: return "global task";
    case ExplorerStatus::RETURNING: return "returning to the start";
    case ExplorerStatus::DONE: return "done";
  }
  return "?";
}

LocalExplorer::LocalExplorer(const LocalExplorerOptions& options) : o_(options), follower_(options.follow) {
  if (!(o_.target_period > 0.0) || !(o_.replan_period > 0.0))
    throw std::invalid_argument("LocalExplorerOptions: target_period and replan_period must be positive");
  if (!(o_.trail_spacing > 0.0)) throw std::invalid_argument("LocalExplorerOptions: trail_spacing must be positive");
}

void LocalExplorer::setGrid(const PlanningGrid& grid) {
  if (!grid.valid()) return;
  grid_ = grid;
  have_grid_ = true;
}

Eigen::Vector2d LocalExplorer::toNorth(const Eigen::Vector2d& v) const {
  const double c = std::cos(o_.odom_heading), s = std::sin(o_.odom_heading);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

Eigen::Vector2d LocalExplorer::fromNorth(const Eigen::Vector2d& v) const {
  const double c = std::cos(o_.odom_heading), s = std::sin(o_.odom_heading);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y()};
}

bool LocalExplorer::tagRead(const std::string& uid, double t, const Eigen::Vector3d& pose) {
  const Eigen::Vector2d xy = pose.head<2>();
  auto it = lrs_.find(uid);
  if (it == lrs_.end()) {
    LrsTag tag;
    tag.uid = uid;
    tag.position = xy;
    tag.memory = PoseMemory(o_.memory);
    tag.last_read = t;
    tag.last_read_position = xy;
    lrs_.emplace(uid, std::move(tag));
    return true;
  }
  // Far from where it was last read: the robot left and came back.
  const bool visit = (it->second.last_read_position - xy).norm() > o_.revisit_distance;
  it->second.last_read = t;
  it->second.last_read_position = xy;
  return visit;
}

std::optional<PoseMemory> LocalExplorer::memoryForVisit(const std::string& uid,
                                                        const std::optional<PoseMemory>& on_tag) {
  auto it = lrs_.find(uid);
  if (it == lrs_.end()) return std::nullopt;
  PoseMemory merged(o_.memory);
  if (on_tag) merged.merge(*on_tag);  // a memory of another resolution is not merged (foreign layout)
  std::set<std::pair<long, long>> cells;
  for (const auto& p : trail_) {
    const Eigen::Vector2d north = toNorth(p - it->second.position);
    if (north.norm() > o_.memory.radius) continue;
    cells.insert({std::lround(north.x() / o_.memory.resolution), std::lround(north.y() / o_.memory.resolution)});
  }
  for (const auto& c : cells)
    merged.addVisit(Eigen::Vector2d::Zero(),
                    Eigen::Vector2d(c.first * o_.memory.resolution, c.second * o_.memory.resolution));
  it->second.memory = merged;
  return merged;
}

std::vector<VisitedPose> LocalExplorer::visitedPoses() const {
  std::vector<VisitedPose> out;
  for (const auto& [uid, tag] : lrs_)
    for (const auto& [cell, count] : tag.memory.cells())
      out.push_back({tag.position + fromNorth(Eigen::Vector2d(cell.first, cell.second) * o_.memory.resolution), count});
  return out;
}

void LocalExplorer::setGlobalGoal(const std::optional<Eigen::Vector2d>& goal) {
  global_goal_ = goal;
  global_reached_ = false;
  last_choice_ = -1e300;  // choose at the next step
  // Back from a global task the robot explores again, also if it had counted itself done before it was sent.
  if (!goal && status_.mode != ExplorerStatus::WAITING) {
    status_.mode = ExplorerStatus::EXPLORING;
    no_frontier_since_ = -1.0;
  }
}

std::optional<bool> LocalExplorer::tagBordersFrontier(const std::string& uid, double radius) const {
  if (status_.mode != ExplorerStatus::EXPLORING) return std::nullopt;
  const auto it = lrs_.find(uid);
  if (it == lrs_.end()) return std::nullopt;
  const auto visited = visitedPoses();
  for (const auto& f : status_.frontiers) {
    if ((f.target - it->second.position).norm() > radius) continue;
    bool seen = false;
    for (const auto& v : visited) seen |= (v.position - f.target).norm() < o_.trail_seen_radius;
    if (!seen) return true;
  }
  return false;
}

Eigen::Vector2d LocalExplorer::localAim(const Eigen::Vector2d& from, const Eigen::Vector2d& goal) const {
  // A tag beyond the rolling grid: aim at the point toward it well inside the grid (the grid rolls along).
  const double reach = 0.4 * std::min(grid_.width, grid_.height) * grid_.resolution;
  Eigen::Vector2d aim = goal;
  if ((goal - from).norm() > reach) aim = from + reach * (goal - from).normalized();
  // A tag lies where a robot stood, but its cell may be inflated now: the nearest enterable cell within 0.5 m.
  int gi, gj;
  if (!grid_.cellOf(aim, &gi, &gj) || grid_.occupancy(gi, gj, o_.path.unknown_occupancy) < o_.path.occ_block)
    return aim;
  const int r = static_cast<int>(std::ceil(0.5 / grid_.resolution));
  double best = 1e300;
  Eigen::Vector2d out = aim;
  for (int dj = -r; dj <= r; ++dj)
    for (int di = -r; di <= r; ++di) {
      const int i = gi + di, j = gj + dj;
      if (!grid_.inside(i, j) || grid_.occupancy(i, j, o_.path.unknown_occupancy) >= o_.path.occ_block) continue;
      const double d = (grid_.center(i, j) - aim).squaredNorm();
      if (d < best) best = d, out = grid_.center(i, j);
    }
  return out;
}

void LocalExplorer::pruneLrs(const Eigen::Vector2d& position) {
  // LRS: the tags within the local grid's bounds (thesis 6.2.2); the grid is centred on the robot.
  const double half = 0.5 * std::max(grid_.width, grid_.height) * grid_.resolution;
  for (auto it = lrs_.begin(); it != lrs_.end();) {
    const Eigen::Vector2d d = it->second.position - position;
    it = (std::fabs(d.x()) > half || std::fabs(d.y()) > half) ? lrs_.erase(it) : std::next(it);
  }
}

void LocalExplorer::chooseTarget(double t, const Eigen::Vector3d& pose) {
  last_choice_ = t;
  last_replan_ = t;
  ++status_.choices;
  if (global_goal_) {
    status_.mode = ExplorerStatus::GLOBAL_TASK;
    status_.target = localAim(pose.head<2>(), *global_goal_);
    if (!replan(pose)) status_.note = "global goal: " + status_.note;
    return;
  }
  if (status_.mode == ExplorerStatus::RETURNING) {
    // Back along the trail: the earliest trail point still within the grid's reach of the robot.
    const double reach = 0.4 * std::min(grid_.width, grid_.height) * grid_.resolution;
    for (size_t k = 0; k < home_index_; ++k)  // the earliest one: loops of the trail are cut short
      if ((trail_[k] - pose.head<2>()).norm() < reach) {
        home_index_ = k;
        break;
      }
    // A trail point may lie in a cell inflated since: aim at the nearest enterable cell; if even that fails, the
    // next earlier trail point at the next choice (the return must not stall on one point).
    status_.target = trail_.empty() ? Eigen::Vector2d::Zero() : localAim(pose.head<2>(), trail_[home_index_]);
    if (!replan(pose) && home_index_ > 0) --home_index_;
    return;
  }
  status_.mode = ExplorerStatus::EXPLORING;
  status_.frontiers = findFrontiers(grid_, o_.frontier);
  // Frontiers under the robot are no target, nor those where the robot's own trail has been before (beyond the
  // rolling grid's memory: seen then, so not unknown).
  const size_t old_trail = trail_.size() > recent_trail_points() ? trail_.size() - recent_trail_points() : 0;
  status_.frontiers.erase(std::remove_if(status_.frontiers.begin(), status_.frontiers.end(),
                                         [&](const Frontier& f) {
                                           if ((f.target - pose.head<2>()).norm() < 2.0 * o_.follow.goal_tolerance)
                                             return true;
                                           for (size_t k = 0; k < old_trail; ++k)
                                             if ((trail_[k] - f.target).norm() < o_.trail_seen_radius) return true;
                                           return false;
                                         }),
                          status_.frontiers.end());
  std::vector<double> bonus(status_.frontiers.size(), 0.0);
  if (status_.target) {
    int current = -1;
    double nearest = 0.5;
    for (size_t k = 0; k < status_.frontiers.size(); ++k) {
      const double d = (status_.frontiers[k].target - *status_.target).norm();
      if (d < nearest) nearest = d, current = static_cast<int>(k);
    }
    if (current >= 0) bonus[current] = o_.commitment;
  }
  const auto choice =
      chooseFrontier(grid_, pose, status_.frontiers, visitedPoses(), teammates_, o_.utility, o_.path, &bonus);
  if (choice.found) {
    no_frontier_since_ = -1.0;
    status_.target = status_.frontiers[choice.frontier].target;
    status_.path = choice.path.points;
    status_.note.clear();
    follower_.setPath(status_.path);
    return;
  }
  status_.note = choice.reason;
  status_.target.reset();
  status_.path.clear();
  follower_.setPath({});
  if (no_frontier_since_ < 0.0) no_frontier_since_ = t;
  if (t - no_frontier_since_ >= o_.done_after) {
    status_.mode = ExplorerStatus::RETURNING;
    status_.note = "no frontier left: returning to the start";
    home_index_ = trail_.empty() ? 0 : trail_.size() - 1;
  }
}

bool LocalExplorer::replan(const Eigen::Vector3d& pose) {
  ++status_.replans;
  if (!status_.target) return false;
  const GridPath p = planGridPath(grid_, pose.head<2>(), *status_.target, teammates_, o_.path);
  if (!p.found) {
    ++status_.plan_failures;
    status_.note = p.reason;
    status_.path.clear();
    follower_.setPath({});
    return false;
  }
  status_.path = p.points;
  follower_.setPath(p.points);
  return true;
}

FollowCommand LocalExplorer::step(double t, const Eigen::Vector3d& pose) {
  FollowCommand stop;
  if (!have_grid_ || !pose.allFinite()) {
    status_.mode = have_grid_ ? status_.mode : ExplorerStatus::WAITING;
    status_.command = stop;
    return stop;
  }
  if (status_.mode == ExplorerStatus::WAITING) status_.mode = ExplorerStatus::EXPLORING;
  const Eigen::Vector2d xy = pose.head<2>();
  if (global_goal_ && status_.mode != ExplorerStatus::GLOBAL_TASK) last_choice_ = -1e300;  // sent while done
  if (status_.mode != ExplorerStatus::RETURNING && (trail_.empty() || (trail_.back() - xy).norm() >= o_.trail_spacing))
    trail_.push_back(xy);
  pruneLrs(xy);
  if (status_.mode == ExplorerStatus::DONE && !global_goal_) {
    status_.command = stop;
    return stop;
  }
  if (status_.mode == ExplorerStatus::RETURNING && !trail_.empty() &&
      (trail_.front() - xy).norm() <= o_.home_tolerance) {
    status_.mode = ExplorerStatus::DONE;
    status_.note = "explored and back at the start";
    follower_.setPath({});
    status_.command = stop;
    return stop;
  }
  // A new choice every target_period, or at once when the plan was used up (a path, no more), but without a
  // reachable frontier at most every target_period (each choice tries A* to every frontier).
  if (t - last_choice_ >= o_.target_period || (status_.target && follower_.path().empty()))
    chooseTarget(t, pose);
  else if (t - last_replan_ >= o_.replan_period) {
    last_replan_ = t;
    if (!replan(pose)) chooseTarget(t, pose);
  }
  // Wedged without any path (the robot stands in cells inflated around it): back out for a while, then choose anew.
  if (!status_.target || !follower_.path().empty()) {
    no_path_since_ = -1.0;
  } else if (no_path_since_ < 0.0) {
    no_path_since_ = t;
  } else if (t - no_path_since_ > o_.follow.stuck_time && t >= free_backout_until_) {
    free_backout_until_ = t + o_.follow.backout_time;
    no_path_since_ = -1.0;
  }
  if (t < free_backout_until_) {
    FollowCommand back;
    back.v = -o_.follow.backout_speed;
    back.state = FollowCommand::BACKING_OUT;
    back.note = "no path from here: backing out";
    if (t + 1e-9 >= free_backout_until_ - 0.5 * o_.replan_period) last_choice_ = -1e300;
    safetyStop(pose, &back);
    status_.command = back;
    return back;
  }
  const bool was_backing_out = follower_.backingOut();
  FollowCommand c = follower_.update(t, pose, grid_);
  if (was_backing_out && !follower_.backingOut()) last_choice_ = -1e300;  // out again: choose anew
  // Give way: a higher-priority teammate close ahead stops the forward motion (turning on the spot stays allowed),
  // until the robot has waited priority_shuffle_time: then it takes precedence for precedence_time.
  bool gave_way = false;
  if (c.v > 0.0 && t >= precedence_until_)
    for (size_t k = 0; k < teammates_.size() && k < gives_way_to_.size(); ++k) {
      if (!gives_way_to_[k]) continue;
      const Eigen::Vector2d d = teammates_[k] - xy;
      const double bearing = std::remainder(std::atan2(d.y(), d.x()) - pose.z(), 2.0 * M_PI);
      if (d.norm() < o_.give_way_distance && std::fabs(bearing) < 75.0 * M_PI / 180.0) {
        c.v = 0.0;
        c.state = FollowCommand::BLOCKED;
        c.note = "giving way to a teammate";
        gave_way = true;
        break;
      }
    }
  if (!gave_way && c.state != FollowCommand::BACKING_OUT) {  // backing out while held up still counts as held up
    giving_way_since_ = -1.0;
  } else if (giving_way_since_ < 0.0) {
    giving_way_since_ = t;
  } else if (t - giving_way_since_ >= o_.priority_shuffle_time) {
    precedence_until_ = t + o_.precedence_time;
    giving_way_since_ = -1.0;
    ++shuffles_;
  }
  if (c.state == FollowCommand::ARRIVED && status_.mode == ExplorerStatus::RETURNING && home_index_ == 0) {
    status_.mode = ExplorerStatus::DONE;  // at the start's cell (within the follower's tolerance)
    status_.note = "explored and back at the start";
    status_.command = stop;
    return stop;
  }
  if (global_goal_ && (*global_goal_ - xy).norm() <= o_.global_goal_tolerance) global_reached_ = true;
  if (c.state == FollowCommand::ARRIVED) {
    // At an aim short of a far tag, or at the enterable cell next to a blocked one: reached if close enough.
    if (global_goal_ && status_.target && (*global_goal_ - *status_.target).norm() <= o_.global_goal_tolerance)
      global_reached_ = true;
    status_.target.reset();
    last_choice_ = -1e300;  // the next step chooses anew
  }
  safetyStop(pose, &c);
  status_.command = c;
  return c;
}

void LocalExplorer::safetyStop(const Eigen::Vector3d& pose, FollowCommand* c) const {
  // Whatever the priorities: no motion toward a teammate closer than safety_distance (ahead when driving forward,
  // behind when backing out). Turning on the spot stays allowed, so a wedged pair still turns apart.
  if (std::fabs(c->v) < 1e-9) return;
  for (const auto& mate : teammates_) {
    const Eigen::Vector2d d = mate - pose.head<2>();
    if (d.norm() >= o_.safety_distance) continue;
    const double bearing = std::fabs(std::remainder(std::atan2(d.y(), d.x()) - pose.z(), 2.0 * M_PI));
    if ((c->v > 0.0 && bearing < M_PI / 2) || (c->v < 0.0 && bearing > M_PI / 2)) {
      c->v = 0.0;
      c->state = FollowCommand::BLOCKED;
      c->note = "a teammate too close";
      return;
    }
  }
}

std::optional<DeploymentDecision> LocalExplorer::deployment(double t, const Eigen::Vector3d& pose,
                                                            const std::vector<Eigen::Vector2d>& other_tags,
                                                            int tags_left) {
  if (!have_grid_ || t - last_deploy_ < o_.deploy_period) return std::nullopt;
  last_deploy_ = t;
  std::vector<Eigen::Vector2d> known = other_tags;
  for (const auto& [uid, tag] : lrs_) known.push_back(tag.position);
  return decideDeployment(pose.head<2>(), known, freeWidth(grid_, pose, o_.deploy), tags_left, o_.deploy);
}

}  // namespace rescue_explore
