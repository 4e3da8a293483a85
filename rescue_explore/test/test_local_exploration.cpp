// Local navigation (eq 6.1), frontiers, the frontier utility (eqs 6.2-6.4) and the deployment policy, on small
// grids whose answers are worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "rescue_explore/deployment.h"
#include "rescue_explore/local_explorer.h"
#include "rescue_explore/local_navigation.h"

using namespace rescue_explore;

namespace {

PlanningGrid uniform(int w, int h, int8_t value, double res = 0.1) {
  PlanningGrid g;
  g.width = w;
  g.height = h;
  g.resolution = res;
  g.values.assign(size_t(w) * h, value);
  return g;
}

void set(PlanningGrid& g, int i, int j, int8_t v) { g.values[size_t(j) * g.width + i] = v; }

}  // namespace

TEST(GridPath, CostOfEquation61ByHand) {
  const PlanningGrid free = uniform(20, 20, 0);
  const GridPathOptions o;
  // 14 straight steps of 0.1 m on free cells: 1.4.
  const auto straight = planGridPath(free, {0.15, 0.15}, {1.55, 0.15}, {}, o);
  ASSERT_TRUE(straight.found) << straight.reason;
  EXPECT_NEAR(straight.cost, 1.4, 1e-9);
  EXPECT_EQ(straight.cells.size(), 15u);
  EXPECT_NEAR(straight.length, 1.4, 1e-9);
  // d is the Manhattan distance: four diagonal steps cost as much as eight straight ones (0.8).
  EXPECT_NEAR(planGridPath(free, {0.15, 0.15}, {0.55, 0.55}, {}, o).cost, 0.8, 1e-9);
  // Occupancy 0.2 everywhere: each step costs d (1 + 5 * 0.2) = 2 d.
  EXPECT_NEAR(planGridPath(uniform(20, 20, 20), {0.15, 0.15}, {1.55, 0.15}, {}, o).cost, 2.8, 1e-9);
}

TEST(GridPath, WallsGapsAndBadRequests) {
  PlanningGrid g = uniform(20, 20, 0);
  for (int j = 0; j < 20; ++j) set(g, 10, j, 100);  // a wall at x = 1.0 .. 1.1
  const GridPathOptions o;
  const auto none = planGridPath(g, {0.55, 1.05}, {1.55, 1.05}, {}, o);
  EXPECT_FALSE(none.found);
  EXPECT_NE(none.reason.find("no path"), std::string::npos);
  set(g, 10, 15, 0);  // a one-cell door at y = 1.5 .. 1.6
  const auto door = planGridPath(g, {0.55, 1.05}, {1.55, 1.05}, {}, o);
  ASSERT_TRUE(door.found);
  bool through = false;
  for (const auto& c : door.cells) through |= (c.i == 10 && c.j == 15);
  EXPECT_TRUE(through);
  for (const auto& c : door.cells) EXPECT_LT(g.occupancy(c.i, c.j), o.occ_block);
  // Diagonals do not cut a blocked corner: a wall with a diagonal gap only is closed.
  PlanningGrid d = uniform(4, 4, 0);
  set(d, 1, 0, 100);
  set(d, 0, 1, 100);
  EXPECT_FALSE(planGridPath(d, {0.05, 0.05}, {0.35, 0.35}, {}, o).found);
  // Never observed cells are 0.5: entered (below occ_block 0.65), unless occ_block is lower.
  PlanningGrid unknown = uniform(10, 10, -1);
  EXPECT_TRUE(planGridPath(unknown, {0.05, 0.05}, {0.95, 0.05}, {}, o).found);
  GridPathOptions strict = o;
  strict.occ_block = 0.5;
  EXPECT_EQ(planGridPath(unknown, {0.05, 0.05}, {0.95, 0.05}, {}, strict).reason, "the goal cell is blocked");
  EXPECT_EQ(planGridPath(unknown, {-1.0, 0.05}, {0.95, 0.05}, {}, o).reason, "the start lies outside the grid");
  EXPECT_EQ(planGridPath(unknown, {std::nan(""), 0.05}, {0.95, 0.05}, {}, o).reason, "the start lies outside the grid");
  EXPECT_EQ(planGridPath(PlanningGrid{}, {0, 0}, {1, 1}, {}, o).reason, "the planning grid is empty or malformed");
  // A robot standing in an inflated wall cell still gets out.
  PlanningGrid inside = uniform(10, 10, 0);
  set(inside, 0, 0, 90);
  EXPECT_TRUE(planGridPath(inside, {0.05, 0.05}, {0.95, 0.05}, {}, o).found);
}

TEST(GridPath, TeammatesAreAvoided) {
  const PlanningGrid g = uniform(30, 30, 0);
  GridPathOptions o;
  o.teammate_radius = 0.3;
  const Eigen::Vector2d mate(1.55, 1.55);
  const auto p = planGridPath(g, {0.25, 1.55}, {2.85, 1.55}, {mate}, o);
  ASSERT_TRUE(p.found);
  for (const auto& pt : p.points) EXPECT_GT((pt - mate).norm(), 0.3);
  EXPECT_GT(p.length, 2.6);  // a detour around the teammate
}

TEST(Frontiers, ClustersAtTheBoundaryOfFreeSpace) {
  PlanningGrid g = uniform(10, 10, -1);
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 5; ++i) set(g, i, j, 0);  // the left half observed free
  set(g, 2, 2, -1);                               // a single unknown cell inside: too small a cluster
  const auto f = findFrontiers(g, FrontierOptions{});
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].cells.size(), 10u);  // column i = 5
  EXPECT_NEAR(f[0].centroid.x(), 0.55, 1e-9);
  EXPECT_NEAR(f[0].centroid.y(), 0.5, 1e-9);
  EXPECT_NEAR(f[0].target.x(), 0.55, 1e-9);
  // A wall between the free and the unknown half: no frontier (occupied cells are not free).
  for (int j = 0; j < 10; ++j) set(g, 4, j, 100);
  EXPECT_TRUE(findFrontiers(g, FrontierOptions{}).empty());
  EXPECT_TRUE(findFrontiers(uniform(10, 10, -1), FrontierOptions{}).empty());  // nothing observed yet
  EXPECT_TRUE(findFrontiers(uniform(10, 10, 0), FrontierOptions{}).empty());   // everything observed
}

TEST(Utility, Equations62To64ByHand) {
  EXPECT_DOUBLE_EQ(headingMembership(0.0), 1.0);
  EXPECT_DOUBLE_EQ(headingMembership(M_PI), 0.0);
  EXPECT_NEAR(headingMembership(M_PI / 2), 0.5, 1e-12);
  EXPECT_NEAR(headingMembership(-M_PI / 2), 0.5, 1e-12);
  EXPECT_NEAR(headingMembership(2 * M_PI), 1.0, 1e-12);
  EXPECT_NEAR(visitedPoseTerm({0, 0}, {{{2, 0}, 2}}, 0.1), 1.0, 1e-12);
  EXPECT_NEAR(visitedPoseTerm({0, 0}, {{{0, 0}, 2}}, 0.1), 20.0, 1e-12);  // d clamped at 0.1 m
  const UtilityOptions o;
  EXPECT_NEAR(frontierUtility({0, 0, 0}, {1, 0}, {}, o), 1.0, 1e-12);   // straight ahead, nothing visited
  EXPECT_NEAR(frontierUtility({0, 0, 0}, {-1, 0}, {}, o), 0.0, 1e-12);  // behind
  EXPECT_NEAR(frontierUtility({0, 0, M_PI / 2}, {0, 1}, {{{0, 2}, 1}}, o), 1.0 - 0.5 * 1.0, 1e-12);
}

TEST(Utility, TheMemoryTurnsTheRobotAway) {
  // Free corridor along x with frontiers at both ends; the robot faces +x, but the tags remember visits near +x.
  PlanningGrid g = uniform(40, 5, 0);
  for (int j = 0; j < 5; ++j) {
    set(g, 0, j, -1);
    set(g, 39, j, -1);
  }
  const auto f = findFrontiers(g, FrontierOptions{});
  ASSERT_EQ(f.size(), 2u);
  const Eigen::Vector3d robot(2.0, 0.25, 0.0);
  const UtilityOptions u;
  const GridPathOptions p;
  const auto ahead = chooseFrontier(g, robot, f, {}, {}, u, p);
  ASSERT_TRUE(ahead.found);
  EXPECT_GT(f[ahead.frontier].target.x(), 3.0);
  const std::vector<VisitedPose> visited{{{3.5, 0.25}, 5}, {{3.0, 0.25}, 3}};
  const auto away = chooseFrontier(g, robot, f, visited, {}, u, p);
  ASSERT_TRUE(away.found);
  EXPECT_LT(f[away.frontier].target.x(), 1.0);
  // The preferred frontier walled off: the next one is taken, after trying both.
  for (int j = 0; j < 5; ++j) set(g, 10, j, 100);
  const auto blocked = chooseFrontier(g, robot, f, visited, {}, u, p);
  ASSERT_TRUE(blocked.found);
  EXPECT_GT(f[blocked.frontier].target.x(), 3.0);
  EXPECT_EQ(blocked.tried, 2);
  EXPECT_EQ(chooseFrontier(g, robot, {}, {}, {}, u, p).reason, "no frontier left");
}

TEST(Deployment, FreeWidthAndPolicy) {
  PlanningGrid g = uniform(40, 12, 0);
  for (int i = 0; i < 40; ++i) {
    set(g, i, 0, 100);   // wall y in [0, 0.1)
    set(g, i, 11, 100);  // wall y in [1.1, 1.2)
  }
  const DeploymentOptions o;
  const auto w = freeWidth(g, {2.0, 0.6, 0.0}, o);
  ASSERT_TRUE(w.known);
  EXPECT_NEAR(w.left, 0.5, 0.051);
  EXPECT_NEAR(w.right, 0.5, 0.051);
  EXPECT_NEAR(w.width, 1.0, 0.1);
  // Heading along the corridor's normal: the walls are ahead and behind, none to the sides within the grid.
  EXPECT_TRUE(std::isinf(freeWidth(g, {2.0, 0.6, M_PI / 2}, o).width));
  EXPECT_FALSE(freeWidth(g, {-5.0, 0.6, 0.0}, o).known);

  const Eigen::Vector2d robot(2.0, 0.6);
  FreeWidth open;
  open.known = true;
  open.width = std::numeric_limits<double>::infinity();
  const auto first = decideDeployment(robot, {}, open, 10, o);
  EXPECT_TRUE(first.deploy);
  EXPECT_EQ(first.reason, "spacing");
  EXPECT_FALSE(decideDeployment(robot, {{2.8, 0.6}}, open, 10, o).deploy);  // 0.8 m < 1 m spacing
  const auto narrow = decideDeployment(robot, {{2.8, 0.6}}, w, 10, o);      // but a 1.0 m passage
  EXPECT_TRUE(narrow.deploy);
  EXPECT_NE(narrow.reason.find("narrow"), std::string::npos);
  EXPECT_FALSE(decideDeployment(robot, {{2.5, 0.6}}, w, 10, o).deploy);  // 0.5 m < 0.6 m even there
  EXPECT_NEAR(decideDeployment(robot, {{2.5, 0.6}}, w, 10, o).nearest_tag, 0.5, 1e-12);
  EXPECT_EQ(decideDeployment(robot, {}, open, 0, o).reason, "no tags left");
}

#include "rescue_explore/path_follower.h"

namespace {
// Integrates a unicycle under the follower's commands for `seconds`; returns the final pose.
Eigen::Vector3d drive(PathFollower& f, Eigen::Vector3d pose, const PlanningGrid& grid, double seconds,
                      FollowCommand* last, double t0 = 0.0, bool frozen = false) {
  const double dt = 0.05;
  for (double t = t0; t < t0 + seconds; t += dt) {
    *last = f.update(t, pose, grid);
    if (frozen) continue;  // wedged: commands have no effect
    pose.x() += last->v * std::cos(pose.z()) * dt;
    pose.y() += last->v * std::sin(pose.z()) * dt;
    pose.z() += last->omega * dt;
  }
  return pose;
}
}  // namespace

TEST(PathFollower, ReachesTheEndOfAnLShapedPath) {
  const PlanningGrid g = uniform(40, 40, 0);
  const auto plan = planGridPath(g, {0.25, 0.25}, {3.05, 2.05}, {}, GridPathOptions{});
  ASSERT_TRUE(plan.found);
  PathFollower f;
  f.setPath(plan.points);
  FollowCommand last;
  const auto end = drive(f, {0.25, 0.25, M_PI}, g, 40.0, &last);  // starts facing away: turns on the spot first
  EXPECT_EQ(last.state, FollowCommand::IDLE);                     // arrived, then idle
  EXPECT_LT((end.head<2>() - Eigen::Vector2d(3.05, 2.05)).norm(), 0.2);
}

TEST(PathFollower, StopsForAnObstacleAndBacksOutWhenWedged) {
  PlanningGrid g = uniform(40, 10, 0);
  PathFollower f;
  std::vector<Eigen::Vector2d> line;
  for (int k = 0; k <= 30; ++k) line.push_back({0.25 + 0.1 * k, 0.45});
  f.setPath(line);
  set(g, 5, 4, 100);  // an obstacle 0.3 m ahead of the robot at x = 0.25, on the path
  FollowCommand c = f.update(0.0, {0.25, 0.45, 0.0}, g);
  EXPECT_EQ(c.state, FollowCommand::BLOCKED);
  EXPECT_EQ(c.v, 0.0);
  // Clear path, but the robot does not move (wedged): after stuck_time it backs out for backout_time.
  set(g, 5, 4, 0);
  FollowCommand last;
  drive(f, {0.25, 0.45, 0.0}, g, 4.5, &last, 1.0, true);
  EXPECT_EQ(last.state, FollowCommand::BACKING_OUT);
  EXPECT_LT(last.v, 0.0);
  EXPECT_TRUE(f.backingOut());
  // After backing out it follows again.
  drive(f, {0.25, 0.45, 0.0}, g, 2.0, &last, 5.5, false);
  EXPECT_EQ(last.state, FollowCommand::FOLLOWING);
  f.setPath({});
  EXPECT_EQ(f.update(10.0, {0.25, 0.45, 0.0}, g).state, FollowCommand::IDLE);
}

TEST(PathFollower, LurkerTrackRelays) {
  auto cmd = [](double v, double omega) {
    FollowCommand c;
    c.v = v;
    c.omega = omega;
    return trackCommandFor(c, 0.4);
  };
  auto is = [](TrackCommand t, int l, int r) { return t.left == l && t.right == r; };
  EXPECT_TRUE(is(cmd(0.3, 0.1), 1, 1));     // forward, small correction: straight on
  EXPECT_TRUE(is(cmd(0.3, 0.5), -1, 1));    // sharp left: spin counter-clockwise
  EXPECT_TRUE(is(cmd(0.0, -0.2), 1, -1));   // turning on the spot, right
  EXPECT_TRUE(is(cmd(-0.1, 0.0), -1, -1));  // backing out
  EXPECT_TRUE(is(cmd(0.0, 0.0), 0, 0));
}

TEST(GridPath, AGoalBehindAClosedDoorHasNoPath) {
  GridPathOptions o;
  PlanningGrid g = uniform(20, 20, 0);
  for (int j = 0; j < 20; ++j) set(g, 10, j, 100);  // a wall at x = 1.0 .. 1.1, its door closed
  const auto p = planGridPath(g, {0.55, 1.05}, {1.55, 1.05}, {}, o);
  EXPECT_FALSE(p.found);
  EXPECT_EQ(p.reason, "no path: the goal is not connected to the start through free cells");
  // The explorer sent there (a GotoRfid tag behind it) keeps no path: the nodelet fails the step after
  // goto_fail_time and the monitoring agent removes the tag.
  LocalExplorerOptions eo;
  LocalExplorer e(eo);
  e.setGrid(g);
  e.setGlobalGoal(Eigen::Vector2d(1.55, 1.05));
  for (double t = 0.0; t < 3.0; t += 0.1) {
    const auto c = e.step(t, Eigen::Vector3d(0.55, 1.05, 0.0));
    EXPECT_LE(c.v, 0.0);  // never forward into the wall
  }
  EXPECT_EQ(e.status().mode, ExplorerStatus::GLOBAL_TASK);
  EXPECT_TRUE(e.status().path.empty());
  EXPECT_FALSE(e.globalGoalReached());
  EXPECT_NE(e.status().note.find("no path"), std::string::npos) << e.status().note;
}
