#include "rescue_common/team.h"

#include <cctype>
#include <cmath>
#include <set>

#include <yaml-cpp/yaml.h>

namespace rescue_common {

const char* toString(TeamMember::Type type) {
  switch (type) {
    case TeamMember::ZERG: return "zerg";
    case TeamMember::LURKER: return "lurker";
    case TeamMember::PEDESTRIAN: return "pedestrian";
  }
  return "?";
}

namespace {

std::string at(const std::string& source, const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? source + ":" + std::to_string(m.line + 1) : source;
}

bool validName(const std::string& s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

}  // namespace

TeamMember teamMemberFromYaml(const YAML::Node& n, const std::string& where) {
  auto fail = [&](const std::string& why) -> TeamFileError { return TeamFileError(where + ": " + why); };
  if (!n.IsMap()) throw fail("an agent is a map {name, type, start}");
  TeamMember m;
  try {
    if (!n["name"]) throw fail("agent without a name");
    m.name = n["name"].as<std::string>();
    if (!validName(m.name))
      throw fail("agent name '" + m.name + "' must start with a letter and hold only letters, digits and '_'");
    const std::string type = n["type"] ? n["type"].as<std::string>() : "zerg";
    if (type == "zerg")
      m.type = TeamMember::ZERG;
    else if (type == "lurker")
      m.type = TeamMember::LURKER;
    else if (type == "pedestrian")
      m.type = TeamMember::PEDESTRIAN;
    else
      throw fail("agent " + m.name + ": type '" + type + "' is not zerg, lurker or pedestrian");
    if (const YAML::Node s = n["start"]) {
      const auto v = s.as<std::vector<double>>();
      if (v.size() != 2 && v.size() != 3)
        throw fail("agent " + m.name + ": start must be [x, y] or [x, y, yaw] (m, m, rad)");
      for (double x : v)
        if (!std::isfinite(x)) throw fail("agent " + m.name + ": start holds a value that is not a finite number");
      m.start = Eigen::Vector3d(v[0], v[1], v.size() == 3 ? v[2] : 0.0);
    }
  } catch (const YAML::Exception& e) { throw fail(std::string("malformed agent: ") + e.msg); }
  return m;
}

namespace {
std::vector<TeamMember> fromRoot(const YAML::Node& root, const std::string& source) {
  if (!root.IsMap() || !root["agents"]) throw TeamFileError(source + ": no `agents` list");
  const YAML::Node agents = root["agents"];
  if (!agents.IsSequence() || agents.size() == 0)
    throw TeamFileError(at(source, agents) + ": `agents` must be a non-empty list");
  std::vector<TeamMember> team;
  std::set<std::string> names;
  for (const YAML::Node& a : agents) {
    TeamMember m = teamMemberFromYaml(a, at(source, a));
    if (!names.insert(m.name).second) throw TeamFileError(at(source, a) + ": agent " + m.name + " is listed twice");
    team.push_back(m);
  }
  return team;
}
}  // namespace

std::vector<TeamMember> loadTeamFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) { throw TeamFileError(path + ": cannot be read"); } catch (const YAML::Exception& e) {
    throw TeamFileError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return fromRoot(root, path);
}

std::vector<TeamMember> parseTeam(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw TeamFileError(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return fromRoot(root, source);
}

const TeamMember* findMember(const std::vector<TeamMember>& team, const std::string& name) {
  for (const auto& m : team)
    if (m.name == name) return &m;
  return nullptr;
}

}  // namespace rescue_common
