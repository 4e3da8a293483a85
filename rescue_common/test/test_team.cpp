// The team-file parser: the fields, their defaults, every rule with the line it names.
#include <fstream>

#include <gtest/gtest.h>

#include "rescue_common/team.h"

using rescue_common::parseTeam;
using rescue_common::TeamFileError;
using rescue_common::TeamMember;

namespace {
std::string errorOf(const std::string& text) {
  try {
    parseTeam(text, "team.yaml");
  } catch (const TeamFileError& e) { return e.what(); }
  return "";
}
}  // namespace

TEST(Team, ReadsNamesTypesAndStarts) {
  const auto team = parseTeam(
      "name: a scenario\nseed: 3\nagents:\n"
      "  - {name: zerg1, type: zerg, start: [0.5, 0.6, 0.0]}\n"
      "  - {name: lurker1, type: lurker, start: [1, 2]}\n"
      "  - {name: responder1, type: pedestrian, start: [3.4, 1.0, 3.14159], route: [[1, 1]]}\n"
      "  - {name: zerg2}\n");
  ASSERT_EQ(team.size(), 4u);
  EXPECT_EQ(team[0].name, "zerg1");
  EXPECT_EQ(team[0].type, TeamMember::ZERG);
  EXPECT_TRUE(team[0].start.isApprox(Eigen::Vector3d(0.5, 0.6, 0.0)));
  EXPECT_EQ(team[1].type, TeamMember::LURKER);
  EXPECT_TRUE(team[1].start.isApprox(Eigen::Vector3d(1, 2, 0)));  // yaw 0 when not given
  EXPECT_EQ(team[2].type, TeamMember::PEDESTRIAN);
  EXPECT_FALSE(team[2].isRobot());
  EXPECT_TRUE(team[0].isRobot() && team[1].isRobot());
  EXPECT_EQ(team[3].type, TeamMember::ZERG);  // the default type, as in a scenario
  EXPECT_TRUE(team[3].start.isZero());
  EXPECT_EQ(rescue_common::findMember(team, "lurker1"), &team[1]);
  EXPECT_EQ(rescue_common::findMember(team, "nobody"), nullptr);
}

TEST(Team, EveryRuleIsAClearErrorWithItsLine) {
  EXPECT_NE(errorOf("seed: 1\n").find("team.yaml: no `agents` list"), std::string::npos);
  EXPECT_NE(errorOf("agents: []\n").find("non-empty list"), std::string::npos);
  EXPECT_NE(errorOf("agents:\n  - {type: zerg}\n").find("team.yaml:2: agent without a name"), std::string::npos);
  EXPECT_NE(errorOf("agents:\n  - {name: zerg1}\n  - {name: 2fast}\n").find("team.yaml:3: agent name '2fast'"),
            std::string::npos);
  EXPECT_NE(errorOf("agents:\n  - {name: a/b}\n").find("must start with a letter"), std::string::npos);
  EXPECT_NE(errorOf("agents:\n  - {name: h1, type: human}\n").find("type 'human' is not zerg, lurker or pedestrian"),
            std::string::npos);
  EXPECT_NE(errorOf("agents:\n  - {name: z, start: [1]}\n").find("start must be [x, y] or [x, y, yaw]"),
            std::string::npos);
  EXPECT_NE(errorOf("agents:\n  - {name: z, start: [1, .nan, 0]}\n").find("not a finite number"), std::string::npos);
  EXPECT_NE(errorOf("agents:\n  - {name: z, start: [1, north]}\n").find("malformed agent"), std::string::npos);
  EXPECT_NE(errorOf("agents:\n  - {name: z}\n  - {name: z}\n").find("team.yaml:3: agent z is listed twice"),
            std::string::npos);
  EXPECT_NE(errorOf("agents: [{name: z}\n").find("team.yaml:"), std::string::npos);  // YAML syntax
}

TEST(Team, AMissingFileIsAnError) {
  EXPECT_THROW(rescue_common::loadTeamFile("/nonexistent/team.yaml"), TeamFileError);
  const std::string path = ::testing::TempDir() + "team.yaml";
  std::ofstream(path) << "agents:\n  - {name: zerg1, start: [1, 2, 3]}\n";
  const auto team = rescue_common::loadTeamFile(path);
  ASSERT_EQ(team.size(), 1u);
  EXPECT_DOUBLE_EQ(team[0].start.z(), 3.0);
}
