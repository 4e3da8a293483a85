// bench/exploration: N robots explore a map headless, from one start, for T simulated minutes. Each robot has the
// shipped pieces: a 4 m Hokuyo (240 deg) cast on the true map, rescue_mapping's rolling local grid and its planning
// copy, and either rescue_explore's LocalExplorer (policy rfid: frontier utility with the visits the tags
// remember, tag deployment, teammate costs) or the baseline below (policy nearest_frontier: explore_lite's
// frontier cost, no memory, no coordination) on the same grid with the same planner and path follower. The true map
// is used only to move the robots and to score: the area seen is the free cells of the true map crossed by a beam.
// One JSON line per simulated minute and a final one.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "rescue_common/tag_layout.h"
#include "rescue_explore/local_explorer.h"
#include "rescue_explore/monitoring_agent.h"
#include "rescue_mapping/occupancy_grid.h"
#include "rescue_sim/map.h"

using namespace rescue_explore;

namespace {

// A Moving AI benchmark map (https://movingai.com/benchmarks/formats.html): "type", "height H", "width W", "map",
// then H rows; '.' and 'G' are free, everything else solid. Row 0 is the north edge.
rescue_sim::OccupancyMap loadMovingAi(const std::string& path, double cell) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open");
  std::string word;
  int w = -1, h = -1;
  for (int k = 0; k < 4 && f >> word; ++k) {
    if (word == "height")
      f >> h;
    else if (word == "width")
      f >> w;
    else if (word == "map")
      break;
    else if (word == "type")
      f >> word;
  }
  if (w <= 0 || h <= 0) throw std::runtime_error(path + ": not a Moving AI map (no width/height header)");
  rescue_sim::OccupancyMap m(w, h, cell, 0.0, 0.0);
  std::string row;
  std::getline(f, row);
  for (int r = 0; r < h; ++r) {
    if (!std::getline(f, row) || static_cast<int>(row.size()) < w)
      throw std::runtime_error(path + ": row " + std::to_string(r) + " is short or missing");
    for (int c = 0; c < w; ++c)
      m.setCell(c, h - 1 - r,
                (row[c] == '.' || row[c] == 'G') ? rescue_sim::OccupancyMap::FREE : rescue_sim::OccupancyMap::OCCUPIED);
  }
  return m;
}

struct Options {
  std::string map;
  int robots = 4;
  double minutes = 10.0;
  std::string policy = "rfid";
  uint32_t seed = 1;
  double cell = 0.4;              // m per cell of a Moving AI map
  double grid_resolution = 0.05;  // m, the robots' local grids (the shipped default is 0.04)
  int tags = 200;                 // per robot
  bool global = false;            // the monitoring agent (policy rfid only)
};

// explore_lite's frontier choice (explore/src/frontier_search.cpp, explore.cpp: cost = potential_scale * distance
// - gain_scale * size, potential_scale 3, gain_scale 1, sizes in metres) on our frontier pieces; no memory.
class NearestFrontier {
 public:
  explicit NearestFrontier(const LocalExplorerOptions& o) : o_(o), follower_(o.follow) {}
  FollowCommand step(double t, const Eigen::Vector3d& pose, const PlanningGrid& grid) {
    if (t - last_choice_ >= o_.target_period || (target_ && follower_.path().empty())) {
      last_choice_ = t;
      auto fs = findFrontiers(grid, o_.frontier);
      std::vector<std::pair<double, int>> order;
      for (size_t k = 0; k < fs.size(); ++k) {
        const double d = (fs[k].target - pose.head<2>()).norm();
        if (d < 2.0 * o_.follow.goal_tolerance) continue;
        order.push_back({3.0 * d - 1.0 * fs[k].cells.size() * grid.resolution, static_cast<int>(k)});
      }
      std::sort(order.begin(), order.end());
      target_.reset();
      follower_.setPath({});
      for (const auto& [cost, k] : order) {
        const auto p = planGridPath(grid, pose.head<2>(), fs[k].target, {}, o_.path);
        if (p.found) {
          target_ = fs[k].target;
          follower_.setPath(p.points);
          break;
        }
      }
    } else if (target_ && t - last_replan_ >= o_.replan_period) {
      last_replan_ = t;
      const auto p = planGridPath(grid, pose.head<2>(), *target_, {}, o_.path);
      follower_.setPath(p.found ? p.points : std::vector<Eigen::Vector2d>{});
      if (!p.found) target_.reset();
    }
    auto c = follower_.update(t, pose, grid);
    if (c.state == FollowCommand::ARRIVED) target_.reset(), last_choice_ = -1e300;
    return c;
  }

 private:
  LocalExplorerOptions o_;
  PathFollower follower_;
  std::optional<Eigen::Vector2d> target_;
  double last_choice_ = -1e300, last_replan_ = -1e300;
};

struct Robot {
  Eigen::Vector3d pose;  // true, map frame
  Eigen::Vector2d start;
  std::unique_ptr<rescue_mapping::OccupancyGrid> grid;
  PlanningGrid planning;
  std::unique_ptr<LocalExplorer> explorer;
  std::unique_ptr<NearestFrontier> baseline;
  double path_length = 0.0;
  int tags_left = 0, deployed = 0, contacts = 0;
  double blocked_by_robot_since = -1.0;
  bool in_deadlock = false;
  bool was_blocked = false;
  std::vector<uint8_t> seen;  // per map cell, for the area per robot
  // The global layer: the tag the robot last perceived, and the tag of its global step.
  std::string at, goal_uid;
  Eigen::Vector2d at_position = Eigen::Vector2d::Zero();
  int edge_serial = 0;
  double goal_since = 0.0, goal_blocked_since = -1.0, last_frontier_report = -1e300;
};

struct Tag {
  std::string uid;
  Eigen::Vector2d position;
  std::vector<uint8_t> memory;  // the pose-memory section
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto next = [&]() -> std::string {
      if (k + 1 >= argc) {
        std::cerr << "exploration_bench: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++k];
    };
    if (a == "--map")
      o.map = next();
    else if (a == "--robots")
      o.robots = std::stoi(next());
    else if (a == "--minutes")
      o.minutes = std::stod(next());
    else if (a == "--policy")
      o.policy = next();
    else if (a == "--seed")
      o.seed = static_cast<uint32_t>(std::stoul(next()));
    else if (a == "--cell")
      o.cell = std::stod(next());
    else if (a == "--grid-resolution")
      o.grid_resolution = std::stod(next());
    else if (a == "--tags")
      o.tags = std::stoi(next());
    else if (a == "--global") {
      const std::string v = next();
      if (v != "on" && v != "off") {
        std::cerr << "exploration_bench: --global takes on or off\n";
        return 2;
      }
      o.global = v == "on";
    } else {
      std::cerr
          << "usage: exploration_bench --map M(.yaml|.map) [--robots N] [--minutes T] [--policy rfid|nearest_frontier] "
             "[--global on|off] [--seed S] [--cell m] [--grid-resolution m] [--tags n]\n";
      return 2;
    }
  }
  if (o.map.empty() || o.robots < 1 || !(o.minutes > 0) || (o.policy != "rfid" && o.policy != "nearest_frontier")) {
    std::cerr << "exploration_bench: needs --map, --robots >= 1, --minutes > 0, --policy rfid or nearest_frontier\n";
    return 2;
  }
  if (o.global && o.policy != "rfid") {
    std::cerr << "exploration_bench: --global on needs --policy rfid (the baseline has no tags)\n";
    return 2;
  }
  rescue_sim::OccupancyMap world;
  try {
    const bool movingai = o.map.size() > 4 && o.map.substr(o.map.size() - 4) == ".map";
    world = movingai ? loadMovingAi(o.map, o.cell) : rescue_sim::OccupancyMap::loadYaml(o.map);
  } catch (const std::exception& e) {
    std::cerr << "exploration_bench: " << e.what() << "\n";
    return 1;
  }
  const int W = world.width(), H = world.height();
  const double res = world.resolution();
  const double radius = 0.2;  // m, the Zerg's footprint
  auto clear = [&](double x, double y, double r) {
    if (world.solid(x, y)) return false;
    for (int k = 0; k < 12; ++k)
      if (world.solid(x + r * std::cos(k * M_PI / 6), y + r * std::sin(k * M_PI / 6))) return false;
    return true;
  };
  // The largest free component (4-connected), and the robots' start: its free cell nearest its centroid with room,
  // the others on cells 0.6 m apart found breadth first from there.
  std::vector<int> comp(static_cast<size_t>(W) * H, -1);
  int best = -1, best_size = 0, c = 0;
  double free_area = 0.0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      if (comp[j * W + i] >= 0 || world.solidCell(i, j)) continue;
      std::vector<int> stack{j * W + i};
      comp[j * W + i] = c;
      int size = 0;
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        ++size;
        const int vi = v % W, vj = v / W;
        for (const auto& d :
             {std::make_pair(1, 0), std::make_pair(-1, 0), std::make_pair(0, 1), std::make_pair(0, -1)}) {
          const int ni = vi + d.first, nj = vj + d.second;
          if (world.inside(ni, nj) && !world.solidCell(ni, nj) && comp[nj * W + ni] < 0) {
            comp[nj * W + ni] = c;
            stack.push_back(nj * W + ni);
          }
        }
      }
      if (size > best_size) best_size = size, best = c;
      ++c;
    }
  free_area = best_size * res * res;
  double cx = 0, cy = 0;
  for (int v = 0; v < W * H; ++v)
    if (comp[v] == best) cx += (v % W + 0.5) * res, cy += (v / W + 0.5) * res;
  cx = world.originX() + cx / best_size;
  cy = world.originY() + cy / best_size;
  // Room around the start: the widest clearance available up to 0.8 m (a real team would not be dropped off in a
  // cluttered corner), then the cells nearest the component's centroid.
  std::vector<Eigen::Vector2d> roomy;
  for (double room : {0.8, 0.6, radius + 0.15}) {
    for (int v = 0; v < W * H; ++v)
      if (comp[v] == best) {
        const double x = world.originX() + (v % W + 0.5) * res, y = world.originY() + (v / W + 0.5) * res;
        if (clear(x, y, room)) roomy.push_back({x, y});
      }
    if (static_cast<int>(roomy.size()) >= 4 * o.robots) break;
    roomy.clear();
  }
  if (roomy.empty()) {
    std::cerr << "exploration_bench: no free cell with room for a robot\n";
    return 1;
  }
  std::sort(roomy.begin(), roomy.end(), [&](const auto& a, const auto& b) {
    return (a - Eigen::Vector2d(cx, cy)).squaredNorm() < (b - Eigen::Vector2d(cx, cy)).squaredNorm();
  });
  std::vector<Eigen::Vector2d> starts{roomy[0]};
  std::sort(roomy.begin(), roomy.end(), [&](const auto& a, const auto& b) {
    return (a - starts[0]).squaredNorm() < (b - starts[0]).squaredNorm();
  });
  for (const auto& p : roomy) {
    if (static_cast<int>(starts.size()) >= o.robots) break;
    bool ok = true;
    for (const auto& s : starts) ok &= (p - s).norm() >= 0.6;
    if (ok) starts.push_back(p);
  }
  if (static_cast<int>(starts.size()) < o.robots) {
    std::cerr << "exploration_bench: room for only " << starts.size() << " robots at the start\n";
    return 1;
  }

  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> heading(-M_PI, M_PI);
  LocalExplorerOptions eo;  // the shipped defaults (config/local_explorer.yaml)
  std::vector<Robot> robots(o.robots);
  const int grid_cells = static_cast<int>(std::lround(4.0 / o.grid_resolution));
  for (int r = 0; r < o.robots; ++r) {
    Robot& R = robots[r];
    R.pose = Eigen::Vector3d(starts[r].x(), starts[r].y(), heading(rng));
    R.start = starts[r];
    rescue_mapping::OccupancyGridOptions go;
    go.resolution = o.grid_resolution;
    go.width = go.height = grid_cells;
    R.grid.reset(new rescue_mapping::OccupancyGrid(go));
    R.grid->recenter(R.pose.x(), R.pose.y());
    if (o.policy == "rfid")
      R.explorer.reset(new LocalExplorer(eo));  // odom = map axes here (north-aligned, heading 0)
    else
      R.baseline.reset(new NearestFrontier(eo));
    R.tags_left = o.tags;
    R.seen.assign(static_cast<size_t>(W) * H, 0);
  }
  std::vector<uint8_t> team_seen(static_cast<size_t>(W) * H, 0);
  std::vector<Tag> tags;
  const double dt = 0.1, fov = 4.18879, range = 4.0;
  const int beams = 241;  // 1 deg (the URG: 0.35 deg; fewer here for speed)
  const double sim_end = o.minutes * 60.0;
  double team_area = 0.0;
  int deadlocks = 0, collisions = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  auto mark = [&](Robot& R, double x, double y) {
    const int i = world.cellX(x), j = world.cellY(y);
    if (!world.inside(i, j) || world.solidCell(i, j)) return;
    const size_t k = static_cast<size_t>(j) * W + i;
    R.seen[k] = 1;
    if (!team_seen[k]) team_seen[k] = 1, team_area += res * res;
  };
  int tag_serial = 0;
  // The monitoring agent at the station; every robot is in radio range of it here (the bench has no radio model).
  MonitoringOptions mo;  // the shipped defaults (config/monitoring_agent.yaml)
  MonitoringAgent monitor(mo);
  TopologicalMap topo;
  std::map<std::string, Eigen::Vector2d> tag_position;
  auto name = [](size_t r) { return "robot" + std::to_string(r); };
  auto apply = [&](const std::vector<MonitorOrder>& orders, double t) {
    for (const auto& order : orders) {
      Robot& R = robots[std::stoul(order.robot.substr(5))];
      if (order.type == MonitorOrder::GOTO_RFID && tag_position.count(order.uid)) {
        R.goal_uid = order.uid;
        R.goal_since = t;
        R.goal_blocked_since = -1.0;
        R.explorer->setGlobalGoal(tag_position.at(order.uid));
      } else if (order.type == MonitorOrder::GLOBAL_PLAN_TERMINATION) {
        R.goal_uid.clear();
        R.explorer->setGlobalGoal(std::nullopt);
      }
    }
  };
  for (int step = 0; step * dt < sim_end; ++step) {
    const double t = step * dt;
    for (size_t r = 0; r < robots.size(); ++r) {
      Robot& R = robots[r];
      // Laser (10 Hz): cast on the true map, score the free cells crossed, insert into the local grid.
      std::vector<float> ranges(beams);
      for (int b = 0; b < beams; ++b) {
        const double a = R.pose.z() - fov / 2 + b * fov / (beams - 1);
        double d = world.raycast(R.pose.x(), R.pose.y(), a, range);
        // Teammates are obstacles to the laser too (circles of the footprint's radius).
        const Eigen::Vector2d dir(std::cos(a), std::sin(a));
        for (size_t q = 0; q < robots.size(); ++q) {
          if (q == r) continue;
          const Eigen::Vector2d m = robots[q].pose.head<2>() - R.pose.head<2>();
          const double along = m.dot(dir), off2 = m.squaredNorm() - along * along;
          if (along > 0 && off2 < radius * radius) d = std::min(d, along - std::sqrt(radius * radius - off2));
        }
        ranges[b] = static_cast<float>(d >= range ? range + 1.0 : d);
        for (double s = 0.0; s < std::min(d, range); s += res * 0.7)
          mark(R, R.pose.x() + s * std::cos(a), R.pose.y() + s * std::sin(a));
      }
      R.grid->recenter(R.pose.x(), R.pose.y());
      R.grid->insertScan(R.pose, ranges, -fov / 2, fov / (beams - 1), 0.02, range);
      // The planning copy at 2 Hz, as local_grid publishes it.
      if (step % 5 == 0) {
        R.planning.width = R.grid->width();
        R.planning.height = R.grid->height();
        R.planning.resolution = R.grid->resolution();
        R.planning.origin = R.grid->origin();
        R.planning.values = rescue_mapping::planningValues(*R.grid, 0.2);
        if (R.explorer) R.explorer->setGrid(R.planning);
      }
      if (R.planning.values.empty()) continue;
      FollowCommand cmd;
      if (R.explorer) {
        // Teammates over the radio (every robot in range here); priorities by index, robot 0 highest.
        std::vector<Eigen::Vector2d> mates;
        std::vector<bool> higher;
        for (size_t q = 0; q < robots.size(); ++q)
          if (q != r) mates.push_back(robots[q].pose.head<2>()), higher.push_back(q < r);
        R.explorer->setTeammates(mates, higher);
        // Tags under the antenna (0.25 m): a visit reads the pose memory, merges the robot's visits, writes it.
        for (auto& tag : tags)
          if ((tag.position - R.pose.head<2>()).norm() < 0.25 && R.explorer->tagRead(tag.uid, t, R.pose)) {
            const auto on_tag = PoseMemory::decode(tag.memory, nullptr);
            if (const auto merged = R.explorer->memoryForVisit(tag.uid, on_tag))
              tag.memory = merged->encode(rescue_common::kPoseMemorySectionBytes);
          }
        if (o.global) {
          // The nearest tag within 0.5 m is the robot's RFID position; each change is an edge of the topological
          // map (displacement between the tags; the bench's robots know their pose).
          const Tag* nearest = nullptr;
          for (const auto& tag : tags)
            if ((tag.position - R.pose.head<2>()).norm() < 0.5 &&
                (!nearest || (tag.position - R.pose.head<2>()).norm() < (nearest->position - R.pose.head<2>()).norm()))
              nearest = &tag;
          if (nearest && nearest->uid != R.at) {
            if (!R.at.empty()) {
              EdgeMeasurement m;
              m.from = R.at;
              m.to = nearest->uid;
              m.displacement = nearest->position - R.at_position;
              m.covariance = 0.01 * Eigen::Matrix2d::Identity();
              topo.addMeasurement(name(r) + "/" + std::to_string(R.edge_serial++), m);
            }
            R.at = nearest->uid;
            R.at_position = nearest->position;
          }
          if (!R.at.empty()) monitor.robotAt(name(r), R.at, t);
          // Frontier tags: every second, the robot's LRS tags within 1.5 m that still border unexplored space.
          if (t - R.last_frontier_report >= 1.0) {
            R.last_frontier_report = t;
            const auto mode = R.explorer->status().mode;
            monitor.setExhausted(name(r), mode == ExplorerStatus::RETURNING || mode == ExplorerStatus::DONE);
            const bool exhausted = mode == ExplorerStatus::RETURNING || mode == ExplorerStatus::DONE;
            for (const auto& [uid, lrs] : R.explorer->lrs())
              if ((lrs.position - R.pose.head<2>()).norm() < 1.5) {
                if (exhausted)
                  monitor.setFrontier(uid, false);  // nothing left around here
                else if (const auto f = R.explorer->tagBordersFrontier(uid, 2.0))
                  monitor.setFrontier(uid, *f);
              }
          }
          if (!R.goal_uid.empty()) {
            if (R.explorer->globalGoalReached()) {
              const std::string uid = R.goal_uid;
              R.goal_uid.clear();
              R.explorer->setGlobalGoal(std::nullopt);
              apply(monitor.taskStatus(name(r), uid, true, t), t);
            } else if (!R.explorer->status().path.empty()) {
              R.goal_blocked_since = -1.0;
            } else if (R.goal_blocked_since < 0) {
              R.goal_blocked_since = t;
            } else if (t - R.goal_blocked_since > 10.0) {  // no path to the tag for 10 s: FAILURE
              const std::string uid = R.goal_uid;
              R.goal_uid.clear();
              R.explorer->setGlobalGoal(std::nullopt);
              apply(monitor.taskStatus(name(r), uid, false, t), t);
            }
          }
        }
        cmd = R.explorer->step(t, R.pose);
        std::vector<Eigen::Vector2d> others;
        for (const auto& tag : tags) others.push_back(tag.position);
        if (const auto d = R.explorer->deployment(t, R.pose, others, R.tags_left); d && d->deploy) {
          char uid[17];
          std::snprintf(uid, sizeof uid, "E0070009%08X", ++tag_serial);
          tags.push_back({uid, R.pose.head<2>(), std::vector<uint8_t>(rescue_common::kPoseMemorySectionBytes, 0)});
          tag_position[uid] = R.pose.head<2>();
          --R.tags_left;
          ++R.deployed;
        }
      } else {
        cmd = R.baseline->step(t, R.pose, R.planning);
      }
      if (std::getenv("EXPLORATION_DUMP") && r == 0 && step == std::atoi(std::getenv("EXPLORATION_DUMP"))) {
        std::ofstream pgm("/tmp/planning.pgm");
        pgm << "P5 " << R.planning.width << " " << R.planning.height << " 255\n";
        for (int j = R.planning.height - 1; j >= 0; --j)
          for (int i = 0; i < R.planning.width; ++i) {
            const int8_t v = R.planning.value(i, j);
            pgm.put(static_cast<char>(v < 0 ? 128 : 255 - static_cast<int>(v * 2.5)));
          }
        std::fprintf(stderr, "dumped at pose %.2f %.2f origin %.2f %.2f\n", R.pose.x(), R.pose.y(),
                     R.planning.origin.x(), R.planning.origin.y());
      }
      if (std::getenv("EXPLORATION_TRACE") && r == 0 && step % 10 == 0) {
        std::fprintf(stderr, "t %.0f pose %.2f %.2f %.2f cmd %s %.2f %.2f", t, R.pose.x(), R.pose.y(), R.pose.z(),
                     followStateName(cmd.state), cmd.v, cmd.omega);
        int unk = 0, fr = 0, occ = 0;
        for (int8_t v : R.planning.values) unk += v < 0, fr += (v >= 0 && v < 30), occ += v >= 65;
        std::fprintf(stderr, " grid %dx%d unknown %d free %d blocked %d", R.planning.width, R.planning.height, unk, fr,
                     occ);
        if (R.explorer) {
          const auto& st = R.explorer->status();
          std::fprintf(stderr, " mode %s frontiers %zu note %s target %.2f %.2f path %zu", explorerModeName(st.mode),
                       st.frontiers.size(), st.note.c_str(), st.target ? st.target->x() : NAN,
                       st.target ? st.target->y() : NAN, st.path.size());
          if (o.global)
            std::fprintf(stderr, " U %zu hops %d task %s plans %d", monitor.frontierTags().size(),
                         monitor.hopsToFrontier(name(r)), R.goal_uid.c_str(), monitor.stats().plans);
        }
        std::fprintf(stderr, "\n");
      }
      // Motion: a unicycle that walls and other robots stop (an episode of blocked commands is one contact; with a
      // teammate, one collision).
      Eigen::Vector3d next = R.pose;
      next.z() = std::remainder(next.z() + cmd.omega * dt, 2.0 * M_PI);
      next.x() += cmd.v * std::cos(next.z()) * dt;
      next.y() += cmd.v * std::sin(next.z()) * dt;
      bool robot_block = false;
      for (size_t q = 0; q < robots.size(); ++q)
        if (q != r && (robots[q].pose.head<2>() - next.head<2>()).norm() < 2 * radius &&
            (robots[q].pose.head<2>() - next.head<2>()).norm() < (robots[q].pose.head<2>() - R.pose.head<2>()).norm())
          robot_block = true;
      const bool moving = std::fabs(cmd.v) > 1e-3;
      if (moving && (!clear(next.x(), next.y(), radius) || robot_block)) {
        if (!R.was_blocked) {  // one contact per episode of blocked commands
          ++R.contacts;
          if (robot_block) ++collisions;
        }
        R.was_blocked = true;
        R.pose.z() = next.z();
        if (robot_block && R.blocked_by_robot_since < 0) R.blocked_by_robot_since = t;
      } else {
        R.path_length += (next.head<2>() - R.pose.head<2>()).norm();
        R.pose = next;
        R.blocked_by_robot_since = -1.0;
        R.in_deadlock = false;
        if (moving) R.was_blocked = false;
      }
      if (R.blocked_by_robot_since >= 0 && t - R.blocked_by_robot_since > 30.0 && !R.in_deadlock) {
        R.in_deadlock = true;  // blocked by a teammate for 30 s: a deadlock (counted once per episode)
        ++deadlocks;
      }
    }
    if (o.global && step % 10 == 0) {  // the station at 1 Hz
      monitor.setMap(topo);
      apply(monitor.update(t), t);
    }
    if ((step + 1) % 600 == 0) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      std::printf("{\"minute\": %d, \"area_m2\": %.1f, \"wall_s\": %.2f}\n", (step + 1) / 600, team_area, wall);
      std::fflush(stdout);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  double path = 0.0, per_robot = 0.0;
  int deployed = 0, contacts = 0, unresolved = 0;
  for (const auto& R : robots) {
    path += R.path_length;
    deployed += R.deployed;
    contacts += R.contacts;
    unresolved += R.in_deadlock ? 1 : 0;
    per_robot += std::count(R.seen.begin(), R.seen.end(), 1) * res * res;
  }
  std::printf(
      "{\"map\": \"%s\", \"policy\": \"%s\", \"robots\": %d, \"minutes\": %.1f, \"seed\": %u, "
      "\"free_area_m2\": %.1f, \"area_m2\": %.1f, \"area_per_robot_m2\": %.1f, \"robot_area_sum_m2\": %.1f, "
      "\"path_m\": %.1f, \"area_per_path_m\": %.3f, \"tags_deployed\": %d, \"collisions\": %d, "
      "\"wall_contacts\": %d, \"deadlocks\": %d, \"unresolved_deadlocks\": %d, \"wall_s\": %.2f, "
      "\"realtime_factor\": %.2f, \"global\": %s, \"monitor_plans\": %d, \"monitor_robots_sent\": %d, "
      "\"monitor_conflicts\": %d, \"monitor_steps_done\": %d, \"monitor_failures\": %d, \"monitor_timeouts\": %d}\n",
      o.map.c_str(), o.policy.c_str(), o.robots, o.minutes, o.seed, free_area, team_area, team_area / o.robots,
      per_robot, path, path > 0 ? team_area / path : 0.0, deployed, collisions, contacts - collisions, deadlocks,
      unresolved, wall, sim_end / std::max(wall, 1e-9), o.global ? "true" : "false", monitor.stats().plans,
      monitor.stats().robots_planned, monitor.stats().conflicts, monitor.stats().accomplished, monitor.stats().failures,
      monitor.stats().timeouts);
  return 0;
}
