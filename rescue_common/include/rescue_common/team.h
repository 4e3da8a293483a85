// The team file: who is out and where each one entered the building. A YAML file with an `agents` list of
// {name, type, start: [x, y, yaw]} (m, m, rad, in the map frame); a rescue_sim scenario is one (its other keys are
// ignored here). Read by the station, the global grid and every DRFID agent, all by this one parser, with one set of
// rules. ROS-free: yaml-cpp.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace YAML {
class Node;
}

namespace rescue_common {

struct TeamMember {
  enum Type { ZERG, LURKER, PEDESTRIAN };
  std::string name;                                 // the agent's namespace, e.g. "zerg1"
  Type type = ZERG;                                 // "zerg" (the default), "lurker" or "pedestrian" (a responder)
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // entry pose in the map (m, m, rad)
  bool isRobot() const { return type != PEDESTRIAN; }
};

const char* toString(TeamMember::Type type);

// A malformed team file: the message names the file, the line and the reason.
class TeamFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One entry of an `agents` list (where: "file:line" or a label for messages). Rules: `name` is required, starts
// with a letter and holds only letters, digits and '_'; `type` is zerg, lurker or pedestrian; `start` is [x, y] or
// [x, y, yaw] of finite numbers ([0, 0, 0] if absent).
TeamMember teamMemberFromYaml(const YAML::Node& node, const std::string& where);

// The whole list: at least one agent, names unique. Throws TeamFileError.
std::vector<TeamMember> loadTeamFile(const std::string& path);
std::vector<TeamMember> parseTeam(const std::string& yaml_text, const std::string& source = "team");

// The member named `name`, or nullptr.
const TeamMember* findMember(const std::vector<TeamMember>& team, const std::string& name);

}  // namespace rescue_common
