// Every shipped scenario loads, its agents start in free space, and each route waypoint is reachable from the one
// before at the planner's clearance (so no agent silently skips part of its route).
#include <dirent.h>

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rescue_common/team.h"
#include "rescue_sim/node_options.h"
#include "rescue_sim/simulator.h"

namespace {

std::vector<std::string> shippedScenarios() {
  std::vector<std::string> out;
  const std::string dir = std::string(RESCUE_SIM_DIR) + "/scenarios";
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 5 && n.substr(n.size() - 5) == ".yaml") out.push_back(dir + "/" + n);
    }
    closedir(d);
  }
  return out;
}

}  // namespace

TEST(ShippedScenarios, LoadAndEveryRouteIsPlannable) {
  const auto files = shippedScenarios();
  ASSERT_GE(files.size(), 5u);  // demo, three thesis-sized maps, outdoor
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const rescue_sim::Scenario sc = rescue_sim::loadScenario(f);
    const rescue_sim::OccupancyMap map = rescue_sim::OccupancyMap::loadYaml(sc.map_yaml);
    const rescue_sim::PathPlanner robots(map, 0.35), walkers(map, 0.3);
    for (const auto& a : sc.agents) {
      SCOPED_TRACE(a.name);
      EXPECT_FALSE(map.solid(a.x, a.y));
      double x = a.x, y = a.y;
      for (const auto& w : a.route) {
        const auto& planner = a.type == rescue_sim::AgentSpec::PEDESTRIAN ? walkers : robots;
        EXPECT_FALSE(planner.plan(x, y, w.first, w.second).empty())
            << "no path from (" << x << ", " << y << ") to (" << w.first << ", " << w.second << ")";
        x = w.first;
        y = w.second;
      }
    }
    for (const auto& t : sc.tags) EXPECT_FALSE(map.solid(t.x, t.y)) << t.uid;
  }
}

TEST(ShippedScenarios, ThesisMapsHaveTheThesisSizes) {
  // Free area within 5 % of the thesis's 263, 589 and 1240 m^2 (SPEC 10.2, Fig. 4.4).
  const std::pair<const char*, double> sizes[] = {{"thesis_263", 263}, {"thesis_589", 589}, {"thesis_1240", 1240}};
  for (const auto& s : sizes) {
    const rescue_sim::Scenario sc =
        rescue_sim::loadScenario(std::string(RESCUE_SIM_DIR) + "/scenarios/" + s.first + ".yaml");
    const double area = rescue_sim::OccupancyMap::loadYaml(sc.map_yaml).freeArea();
    EXPECT_NEAR(area, s.second, 0.05 * s.second) << s.first;
  }
}

TEST(ShippedScenarios, MalformedScenariosFailWithAReason) {
  const std::string dir = ::testing::TempDir();
  auto expectFailure = [&](const std::string& body, const std::string& fragment) {
    const std::string path = dir + "bad_scenario.yaml";
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(body.c_str(), f);
    std::fclose(f);
    try {
      rescue_sim::loadScenario(path);
      ADD_FAILURE() << "accepted: " << body;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expectFailure("agents: []\n", "map");
  expectFailure("map: m.yaml\nagents: []\n", "no agent");
  expectFailure("map: m.yaml\nagents: [{name: a, type: tank}]\n", "tank");
  expectFailure("map: m.yaml\nduration: -3\nagents: [{name: a}]\n", "bad_scenario.yaml:2: duration: must be > 0");
  expectFailure("map: m.yaml\nheights: [{type: ramp, x: [2, 1], y: [0, 1]}]\nagents: [{name: a}]\n", "heights[0]");
  expectFailure("map: m.yaml\nagents: [{name: a, start: [1]}]\n", "start must be [x, y] or [x, y, yaw]");
  expectFailure("map: [\n", "scenario");
  // What a user gets wrong: each is refused with the line and the reason, never run with a silent default.
  expectFailure("map: m.yaml\nagents:\n  - {name: a, speed: -0.3}\n",
                "bad_scenario.yaml:3: agents[0].speed: must be > 0");
  expectFailure("map: m.yaml\nvictims:\n  - {x: .nan, y: 2}\nagents: [{name: a}]\n",
                "bad_scenario.yaml:3: victims[0].x: must be a finite number");
  expectFailure("map: m.yaml\nvictims:\n  - {x: 1}\nagents: [{name: a}]\n", "victims[0]: needs x and y");
  expectFailure("map: m.yaml\nvictims:\n  - {x: 1, y: 2, occlusion: 1.5}\nagents: [{name: a}]\n",
                "victims[0].occlusion");
  expectFailure("map: m.yaml\nfakes:\n  - {type: toaster, x: 1, y: 2}\nagents: [{name: a}]\n",
                "'toaster' is not heat, face, motion, blanket, power_supply, wood or cup");
  expectFailure("map: m.yaml\nagents:\n  - {name: a, sped: 0.3}\n",
                "agents[0].sped: unknown key (did you mean 'speed'?)");
  expectFailure("map: m.yaml\nduraton: 30\nagents: [{name: a}]\n",
                "bad_scenario.yaml:2: duraton: unknown key (did you mean 'duration'?)");
  expectFailure("map: m.yaml\nagents:\n  - {name: a, route: [[1, 2], [3]]}\n",
                "agents[0].route[1]: must hold 2 numbers");
  expectFailure("map: m.yaml\nagents: [{name: a}, {name: a}]\n", "a is listed twice");
  expectFailure("map: m.yaml\ntags: [{uid: E007, x: 1, y: 1}]\nagents: [{name: a}]\n", "16 upper-case hex digits");
  expectFailure("map: m.yaml\nrates: {step: 0}\nagents: [{name: a}]\n", "rates.step: must be > 0");
  expectFailure("map: m.yaml\nagents:\n  - name: a\n    lasers: [{beams: 1}]\n",
                "agents[0].lasers[0].beams: must be in [2");
  // Mounts are the robot description's (rescue_description), not the scenario's.
  expectFailure("map: m.yaml\nagents:\n  - name: a\n    lasers: [{x: 0.2}]\n",
                "agents[0].lasers[0].x: a laser's mount comes from the robot's URDF");
  expectFailure("map: m.yaml\ncamera: {height: 0.4}\nagents: [{name: a}]\n",
                "camera.height: the cameras' mounts come from the robot's URDF");
  expectFailure("map: m.yaml\nradio: {max_range: .inf}\nagents: [{name: a}]\n",
                "radio.max_range: must be a finite number");
  // An exploring robot has neither a route nor distance drops; responders do not explore.
  expectFailure("map: m.yaml\nagents:\n  - {name: a, mode: wander}\n", "agents[0].mode: must be route or explore");
  expectFailure("map: m.yaml\nagents:\n  - {name: a, mode: explore, route: [[1, 2]]}\n",
                "agents[0].route: an agent with mode: explore has no route");
  expectFailure("map: m.yaml\nagents:\n  - {name: a, mode: explore, tag_drop_distance: 2}\n",
                "agents[0].tag_drop_distance: an agent with mode: explore releases tags");
  expectFailure("map: m.yaml\nagents:\n  - {name: a, type: pedestrian, mode: explore}\n", "only robots explore");
  // Floors: the earlier slip model's key says what replaced it; a preset must exist; a zone needs a floor.
  expectFailure("map: m.yaml\nslippery: [{x: [0, 1], y: [0, 1], slip_ratio_sigma: 0.3}]\nagents: [{name: a}]\n",
                "slippery[0].slip_ratio_sigma: is gone: slip now follows from the surface");
  expectFailure("map: m.yaml\nslippery: [{x: [0, 1], y: [0, 1], surface: ice}]\nagents: [{name: a}]\n",
                "slippery[0].surface: 'ice' is not dry_concrete");
  expectFailure("map: m.yaml\nslippery: [{x: [0, 1], y: [0, 1]}]\nagents: [{name: a}]\n", "needs a surface");
  expectFailure("map: m.yaml\nground: {friction: 0}\nagents: [{name: a}]\n", "ground.friction: must be > 0");
}

TEST(ShippedScenarios, FloorsFromPresetsAndNumbers) {
  const std::string path = ::testing::TempDir() + "floor_scenario.yaml";
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(
      "map: m.yaml\nslippery:\n  - {x: [0, 1], y: [0, 1], surface: loose_debris, friction: 0.6}\n"
      "ground: {surface: steel_plate}\nwheels: {axle_distance: 0.3, slip_threshold: 0.1}\nagents: [{name: a}]\n",
      f);
  std::fclose(f);
  const rescue_sim::Scenario s = rescue_sim::loadScenario(path);
  ASSERT_EQ(s.slippery.size(), 1u);
  EXPECT_NEAR(s.slippery[0].surface.friction, 0.6, 1e-12);             // the number over the preset's 0.5
  EXPECT_NEAR(s.slippery[0].surface.rolling_resistance, 0.12, 1e-12);  // the preset's
  EXPECT_NEAR(s.ground.friction, 0.3, 1e-12);
  EXPECT_NEAR(s.wheels.axle_distance, 0.3, 1e-12);
  EXPECT_NEAR(s.slip_threshold, 0.1, 1e-12);
}

TEST(ShippedScenarios, AgentsReadAsTheTeamFileReadsThem) {
  // The station and the DRFID agents read a scenario through rescue_common's team parser: same names, types, starts.
  for (const std::string& f : shippedScenarios()) {
    SCOPED_TRACE(f);
    const rescue_sim::Scenario sc = rescue_sim::loadScenario(f);
    const auto team = rescue_common::loadTeamFile(f);
    ASSERT_EQ(team.size(), sc.agents.size());
    for (size_t i = 0; i < team.size(); ++i) {
      EXPECT_EQ(team[i].name, sc.agents[i].name);
      EXPECT_EQ(team[i].isRobot(), sc.agents[i].type != rescue_sim::AgentSpec::PEDESTRIAN);
      EXPECT_DOUBLE_EQ(team[i].start.x(), sc.agents[i].x);
      EXPECT_DOUBLE_EQ(team[i].start.z(), sc.agents[i].theta);
    }
  }
}

TEST(NodeOptions, ShippedConfigEqualsTheDefaults) {
  const auto diff = rescue_common::compareWithDefaults(std::string(RESCUE_SIM_DIR) + "/config/simulator.yaml",
                                                       rescue_sim::simulatorParameters());
  std::string all;
  for (const auto& d : diff) all += "\n  " + d;
  EXPECT_TRUE(diff.empty()) << all;
}
