// The local explorer end to end in a small world simulated here: a 10 m x 6 m building of two rooms joined by a
// door, a robot with a 4 m laser that sees what its line of sight reaches, its 4 m rolling grid made from that,
// and a unicycle that moves as commanded (a wall stops it). The explorer must see most of the building by itself,
// never touch a wall, write its visits into the tags it reads, and report done when nothing is left.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "rescue_explore/local_explorer.h"

using namespace rescue_explore;

namespace {

// The true world at 0.05 m: walls around, a wall at x = 5 with a 0.9 m door, a pillar in the left room.
struct World {
  static constexpr double res = 0.05;
  int w = 200, h = 120;
  std::vector<uint8_t> occ;
  World() : occ(size_t(200) * 120, 0) {
    // Walls 0.1 m thick (two cells), so that the 0.1 m local cells see them.
    for (int i = 0; i < w; ++i) occ[i] = occ[w + i] = occ[size_t(h - 1) * w + i] = occ[size_t(h - 2) * w + i] = 1;
    for (int j = 0; j < h; ++j)
      occ[size_t(j) * w] = occ[size_t(j) * w + 1] = occ[size_t(j) * w + w - 1] = occ[size_t(j) * w + w - 2] = 1;
    for (int j = 0; j < h; ++j)
      if (j * res < 2.5 || j * res > 3.4) occ[size_t(j) * w + 100] = occ[size_t(j) * w + 101] = 1;
    for (int j = 60; j < 70; ++j)
      for (int i = 40; i < 50; ++i) occ[size_t(j) * w + i] = 1;
  }
  bool solid(double x, double y) const {
    const int i = static_cast<int>(std::floor(x / res)), j = static_cast<int>(std::floor(y / res));
    return i < 0 || j < 0 || i >= w || j >= h || occ[size_t(j) * w + i];
  }
  double clearance(double x, double y, double r) const {  // is any solid cell within r?
    for (double dy = -r; dy <= r; dy += res / 2)
      for (double dx = -r; dx <= r; dx += res / 2)
        if (dx * dx + dy * dy <= r * r && solid(x + dx, y + dy)) return false;
    return true;
  }
  // Visible from (x, y) within range: the ray reaches the point without crossing a solid cell before it.
  bool visible(double x, double y, double px, double py, double range) const {
    const double d = std::hypot(px - x, py - y);
    if (d > range) return false;
    // Up to the border of the 0.1 m local cell at (px, py): a wall cell is seen by its face.
    const double reach = d - 0.075;
    for (double s = res / 2; s < reach; s += res / 2) {
      const double f = s / d;
      if (solid(x + f * (px - x), y + f * (py - y))) return false;
    }
    return true;
  }
};

// The robot's 4 m local grid at 0.1 m centred on it: what it sees now plus what it saw before (kept while the
// grid rolls), with walls inflated as the planning copy does (0.2 m blocked, 0.35 m costly).
struct LocalMap {
  std::map<std::pair<int, int>, int8_t> seen;  // global 0.1 m cells -> 0 / 100
  PlanningGrid grid(const World& world, const Eigen::Vector2d& robot, std::set<std::pair<int, int>>* explored) {
    const double res = 0.1;
    const int n = 40;
    for (int j = -20; j < 20; ++j)
      for (int i = -20; i < 20; ++i) {
        const int gi = static_cast<int>(std::floor(robot.x() / res)) + i,
                  gj = static_cast<int>(std::floor(robot.y() / res)) + j;
        const double cx = (gi + 0.5) * res, cy = (gj + 0.5) * res;
        if (world.visible(robot.x(), robot.y(), cx, cy, 4.0)) {
          seen[{gi, gj}] = world.solid(cx, cy) ? 100 : 0;
          if (!world.solid(cx, cy) && std::hypot(cx - robot.x(), cy - robot.y()) <= 4.0) explored->insert({gi, gj});
        }
      }
    PlanningGrid g;
    g.width = g.height = n;
    g.resolution = res;
    const int i0 = static_cast<int>(std::floor(robot.x() / res)) - 20,
              j0 = static_cast<int>(std::floor(robot.y() / res)) - 20;
    g.origin = Eigen::Vector2d(i0 * res, j0 * res);
    g.values.assign(size_t(n) * n, -1);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const auto it = seen.find({i0 + i, j0 + j});
        if (it == seen.end()) continue;
        int8_t v = it->second;
        if (v == 0)  // inflation around seen walls
          for (int dj = -3; dj <= 3 && v < 70; ++dj)
            for (int di = -3; di <= 3; ++di) {
              const auto o = seen.find({i0 + i + di, j0 + j + dj});
              if (o == seen.end() || o->second < 100) continue;
              const double d = std::hypot(di, dj) * res;
              v = std::max<int8_t>(v, d <= 0.2 ? 70 : (d <= 0.35 ? 30 : 0));
            }
        g.values[size_t(j) * n + i] = v;
      }
    return g;
  }
};

}  // namespace

TEST(LocalExplorer, ExploresTwoRoomsAloneWithoutTouchingAWall) {
  const World world;
  LocalMap local;
  LocalExplorerOptions o;
  LocalExplorer explorer(o);
  Eigen::Vector3d pose(1.0, 1.0, 0.3);
  std::set<std::pair<int, int>> explored;
  double min_clearance_ok = true, travelled = 0.0;
  const double dt = 0.1;
  ExplorerStatus::Mode last_mode = ExplorerStatus::WAITING;
  double t = 0.0;
  for (; t < 400.0; t += dt) {
    if (std::fmod(t, 0.5) < dt / 2) explorer.setGrid(local.grid(world, pose.head<2>(), &explored));
    const auto c = explorer.step(t, pose);
    last_mode = explorer.status().mode;
    if (getenv("EXPLORER_TRACE"))
      std::printf("t %.0f pose %.2f %.2f %.2f mode %s frontiers %zu target %d note %s cmd %s %.2f %.2f\n", t, pose.x(),
                  pose.y(), pose.z(), explorerModeName(last_mode), explorer.status().frontiers.size(),
                  explorer.status().target ? 1 : 0, explorer.status().note.c_str(), followStateName(c.state), c.v,
                  c.omega);
    if (last_mode == ExplorerStatus::DONE) break;
    Eigen::Vector3d next = pose;
    next.z() += c.omega * dt;
    next.x() += c.v * std::cos(next.z()) * dt;
    next.y() += c.v * std::sin(next.z()) * dt;
    if (world.clearance(next.x(), next.y(), 0.12)) {  // the wall stops the robot (a 0.12 m core footprint)
      travelled += (next.head<2>() - pose.head<2>()).norm();
      pose = next;
    } else {
      pose.z() = next.z();
    }
    if (!world.clearance(pose.x(), pose.y(), 0.12)) min_clearance_ok = false;
  }
  // Free area of the building: 10 m x 6 m less walls and pillar, at 0.1 m cells.
  int free_cells = 0;
  for (int j = 0; j < 60; ++j)
    for (int i = 0; i < 100; ++i)
      if (!world.solid((i + 0.5) * 0.1, (j + 0.5) * 0.1)) ++free_cells;
  const double share = static_cast<double>(explored.size()) / free_cells;
  std::printf("explored %.0f %% of the building in %.0f s, %.1f m travelled, mode %s\n", 100 * share, t, travelled,
              explorerModeName(last_mode));
  EXPECT_GT(share, 0.9);
  EXPECT_EQ(last_mode, ExplorerStatus::DONE);  // nothing left, and back home
  EXPECT_LT((pose.head<2>() - Eigen::Vector2d(1.0, 1.0)).norm(), 0.4);
  EXPECT_TRUE(min_clearance_ok);
  // Both rooms: the far room's corner area was seen.
  EXPECT_TRUE(explored.count({90, 50}));
  EXPECT_GT(explorer.trail().size(), 10u);
}

TEST(LocalExplorer, WritesItsVisitsAndAvoidsWhatTagsRemember) {
  LocalExplorerOptions o;
  LocalExplorer e(o);
  // A free 4 m grid around the robot: frontiers on all four borders.
  PlanningGrid g;
  g.width = g.height = 40;
  g.resolution = 0.1;
  g.origin = Eigen::Vector2d(-2.0, -2.0);
  g.values.assign(1600, 0);
  e.setGrid(g);
  // The robot came from the west along y = 0.
  for (int k = 0; k <= 15; ++k) e.step(0.0, Eigen::Vector3d(-1.5 + 0.1 * k, 0.0, 0.0));  // trail -1.5, -1.2, .., 0
  EXPECT_TRUE(e.tagRead("T1", 1.0, {0.0, 0.0, 0.0}));
  EXPECT_FALSE(e.tagRead("T1", 1.2, {0.1, 0.0, 0.0}));  // still at the tag: the same visit
  EXPECT_FALSE(e.memoryForVisit("T9", std::nullopt));   // never read: nothing to write
  const auto m = *e.memoryForVisit("T1", std::nullopt);
  EXPECT_EQ(m.count(0, 0), 1);
  EXPECT_EQ(m.count(-2, 0), 1);  // 1 m west: -0.9 and -1.2 m fall in it, counted once per visit
  EXPECT_EQ(m.count(-3, 0), 1);
  EXPECT_EQ(m.size(), 4);  // cells 0, -1, -2, -3
  EXPECT_EQ(m.count(0, 1), 0);
  // Another robot's memory on the tag adds up.
  PoseMemory other;
  other.addVisit({0, 0}, {0.0, 1.5});
  const auto merged = *e.memoryForVisit("T1", other);
  EXPECT_EQ(merged.count(0, 3), 1);
  EXPECT_EQ(merged.count(0, 0), 1);
  // Heading east, but the tag remembers heavy traffic to the east: the robot turns elsewhere.
  PoseMemory busy;
  for (int k = 0; k < 30; ++k) busy.addVisit({0, 0}, {1.5, 0.0});
  e.memoryForVisit("T1", busy);
  e.step(10.0, Eigen::Vector3d(0.0, 0.0, 0.0));
  ASSERT_TRUE(e.status().target);
  EXPECT_LT(e.status().target->x(), 1.0);
  // For the monitoring agent: T1 borders unexplored space (the grid's free border, 2 m away, not remembered).
  EXPECT_EQ(e.tagBordersFrontier("T1", 2.5), std::optional<bool>(true));
  EXPECT_EQ(e.tagBordersFrontier("T1", 0.5), std::optional<bool>(false));
}

TEST(LocalExplorer, NoFrontierMeansDoneAfterReturningHome) {
  LocalExplorerOptions o;
  o.done_after = 2.0;
  o.frontier.border_is_frontier = false;
  LocalExplorer e(o);
  // A closed room, all observed: no frontier.
  PlanningGrid g;
  g.width = g.height = 40;
  g.resolution = 0.1;
  g.values.assign(1600, 0);
  for (int k = 0; k < 40; ++k) g.values[k] = g.values[1560 + k] = g.values[40 * k] = g.values[40 * k + 39] = 100;
  e.setGrid(g);
  Eigen::Vector3d pose(1.0, 1.0, 0.0);
  for (double x = 1.0; x <= 3.0; x += 0.1) e.step(0.0, Eigen::Vector3d(x, 1.0, 0.0));  // a trail from (1, 1)
  pose = Eigen::Vector3d(3.0, 1.0, 0.0);
  double t = 0.1;
  for (; t < 60.0 && e.status().mode != ExplorerStatus::DONE; t += 0.1) {
    const auto c = e.step(t, pose);
    pose.z() += c.omega * 0.1;
    pose.x() += c.v * std::cos(pose.z()) * 0.1;
    pose.y() += c.v * std::sin(pose.z()) * 0.1;
  }
  EXPECT_EQ(e.status().mode, ExplorerStatus::DONE);
  EXPECT_LT((pose.head<2>() - Eigen::Vector2d(1.0, 1.0)).norm(), 0.35);
  EXPECT_EQ(e.step(t + 1.0, pose).v, 0.0);
  // Sent out by the monitoring agent while done: the global goal drives it, and it is reached.
  e.setGlobalGoal(Eigen::Vector2d(2.5, 2.5));
  ASSERT_TRUE(e.hasGlobalGoal());
  for (t += 1.0; t < 120.0 && !e.globalGoalReached(); t += 0.1) {
    const auto c = e.step(t, pose);
    EXPECT_EQ(e.status().mode, ExplorerStatus::GLOBAL_TASK);
    pose.z() += c.omega * 0.1;
    pose.x() += c.v * std::cos(pose.z()) * 0.1;
    pose.y() += c.v * std::sin(pose.z()) * 0.1;
  }
  EXPECT_TRUE(e.globalGoalReached());
  EXPECT_LE((pose.head<2>() - Eigen::Vector2d(2.5, 2.5)).norm(), o.global_goal_tolerance + 1e-9);
  // GLOBAL_PLAN_TERMINATION: it explores locally again (and, the room being closed, counts itself done anew).
  e.setGlobalGoal(std::nullopt);
  EXPECT_EQ(e.status().mode, ExplorerStatus::EXPLORING);
  e.step(t, pose);
  EXPECT_EQ(e.status().mode, ExplorerStatus::EXPLORING);
  EXPECT_FALSE(e.tagBordersFrontier("nothing", 2.0).has_value());
  // Before any grid: waiting, no motion.
  LocalExplorer fresh(o);
  EXPECT_EQ(fresh.step(0.0, pose).v, 0.0);
  EXPECT_EQ(fresh.status().mode, ExplorerStatus::WAITING);
}

TEST(LocalExplorer, AnAllUnknownGridMovesNothing) {
  // A grid that was never observed (a laser that has not reported yet, or a broken one): no free cell, so no
  // frontier; the robot stays where it is and says why, and after done_after it is done where it started.
  LocalExplorerOptions o;
  o.done_after = 2.0;
  LocalExplorer e(o);
  PlanningGrid g;
  g.width = g.height = 40;
  g.resolution = 0.1;
  g.origin = Eigen::Vector2d(-2.0, -2.0);
  g.values.assign(1600, -1);
  e.setGrid(g);
  for (double t = 0.0; t < 5.0; t += 0.1) {
    const auto c = e.step(t, Eigen::Vector3d(0.0, 0.0, 0.0));
    EXPECT_EQ(c.v, 0.0);
    EXPECT_EQ(c.omega, 0.0);
  }
  EXPECT_EQ(e.status().mode, ExplorerStatus::DONE);
  EXPECT_TRUE(e.status().frontiers.empty());
  // A malformed grid is ignored (the last good one stays).
  PlanningGrid bad = g;
  bad.values.resize(10);
  e.setGrid(bad);
  EXPECT_EQ(e.step(6.0, Eigen::Vector3d(0.0, 0.0, 0.0)).v, 0.0);
  // A pose that is not finite stops the robot.
  LocalExplorer f(o);
  f.setGrid(g);
  EXPECT_EQ(f.step(0.0, Eigen::Vector3d(std::nan(""), 0.0, 0.0)).v, 0.0);
}

TEST(LocalExplorer, GivesWayToAHigherPriorityTeammateAhead) {
  LocalExplorerOptions o;
  PlanningGrid g;
  g.width = g.height = 40;
  g.resolution = 0.1;
  g.origin = Eigen::Vector2d(-2.0, -2.0);
  // A corridor along x (rows 17..22 free, the rest walls): its only frontiers are its east and west ends.
  g.values.assign(1600, 100);
  for (int j = 17; j <= 22; ++j)
    for (int i = 0; i < 40; ++i) g.values[j * 40 + i] = 0;
  auto firstCommand = [&](const std::vector<Eigen::Vector2d>& mates, const std::vector<bool>& higher) {
    LocalExplorer e(o);
    e.setGrid(g);
    e.setTeammates(mates, higher);
    FollowCommand c;
    for (double t = 0.0; t < 3.0; t += 0.1) {
      c = e.step(t, Eigen::Vector3d(0.0, 0.0, 0.0));  // facing east, along the corridor
      if (c.v > 0.0 || c.state == FollowCommand::BLOCKED) break;
    }
    return c;
  };
  // Alone, the robot drives off; a higher-priority teammate 0.5 m ahead stops it; a lower-priority one does not.
  EXPECT_GT(firstCommand({}, {}).v, 0.0);
  const auto blocked = firstCommand({{0.5, 0.0}}, {true});
  EXPECT_EQ(blocked.v, 0.0);
  EXPECT_EQ(blocked.note, "giving way to a teammate");
  EXPECT_NE(firstCommand({{0.5, 0.0}}, {false}).note, "giving way to a teammate");
  EXPECT_NE(firstCommand({{-0.5, 0.0}}, {true}).note, "giving way to a teammate");  // behind: no reason to stop
  // Any teammate, of any priority, closer than safety_distance ahead: no forward motion.
  const auto close = firstCommand({{0.35, 0.0}}, {false});
  EXPECT_EQ(close.v, 0.0);
  EXPECT_EQ(close.note, "a teammate too close");
  // A higher-priority teammate standing still ahead: after 10 s of giving way the robot takes precedence and moves.
  LocalExplorer e(o);
  e.setGrid(g);
  e.setTeammates({{0.6, 0.0}}, {true});
  double moved_at = -1.0;
  for (double t = 0.0; t < 15.0 && moved_at < 0.0; t += 0.1)
    if (e.step(t, Eigen::Vector3d(0.0, 0.0, 0.0)).v > 0.0) moved_at = t;
  EXPECT_GE(moved_at, o.priority_shuffle_time);
  EXPECT_LT(moved_at, o.priority_shuffle_time + 1.0);
  EXPECT_EQ(e.priorityShuffles(), 1);
}
