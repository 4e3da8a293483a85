// The team as the command post sees it (thesis 2.5.3, IncidentCommander): every agent's kind, what it is doing, its
// battery, tags left, distance travelled and the age of its last message. Qt-free and ROS-free: the panels feed it
// with times and values taken from their messages and draw what it says.
#pragma once

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace rescue_gui {

enum class AgentKind { ZERG, LURKER, RESPONDER, UNKNOWN };
// What an agent does; LOST is never set, it is what an agent silent for longer than lost_after shows.
enum class AgentMode { EXPLORING, GOING_TO_TARGET, TELEOPERATED, STOPPED, LOST };

std::string kindName(AgentKind k);
std::string modeName(AgentMode m);
// "zerg", "lurker", "pedestrian"/"responder" (a scenario's or team file's type) -> kind; anything else UNKNOWN.
AgentKind kindFromType(const std::string& type);

struct AgentStatus {
  std::string name;
  AgentKind kind = AgentKind::UNKNOWN;
  AgentMode mode = AgentMode::EXPLORING;
  double battery_v = std::numeric_limits<double>::quiet_NaN();     // V (NaN: not reported)
  int tags_left = -1;                                              // tags in the releaser (-1: not reported)
  double distance_m = 0.0;                                         // m travelled, from its positions
  double last_message = -std::numeric_limits<double>::infinity();  // s, time of its last message of any kind
  bool have_position = false;
  double x = 0.0, y = 0.0;  // m, its last position (any frame the caller keeps to)
};

struct TeamOptions {
  double stale_after = 2.0;  // s of silence before an agent is greyed out
  double lost_after = 10.0;  // s of silence before it shows as LOST
  double max_step = 2.0;     // m: a position jump larger than this (a relocalisation) adds no distance
};

class Team {
 public:
  explicit Team(const TeamOptions& options = TeamOptions()) : options_(options) {}
  void addAgent(const std::string& name, AgentKind kind);
  bool has(const std::string& name) const { return agents_.count(name) > 0; }
  // Each returns false (and changes nothing) for an agent that was never added or a non-finite value.
  bool heard(const std::string& name, double t);
  bool position(const std::string& name, double t, double x, double y);
  bool battery(const std::string& name, double t, double volts);
  bool tagsLeft(const std::string& name, double t, int tags);
  bool setMode(const std::string& name, AgentMode mode);
  const AgentStatus* find(const std::string& name) const;
  std::vector<std::string> names() const;                 // in the order they were added
  double age(const std::string& name, double now) const;  // s since its last message (inf: never heard)
  bool stale(const std::string& name, double now) const;
  AgentMode displayedMode(const std::string& name, double now) const;
  const TeamOptions& options() const { return options_; }

 private:
  AgentStatus* get(const std::string& name);
  TeamOptions options_;
  std::map<std::string, AgentStatus> agents_;
  std::vector<std::string> order_;
};

}  // namespace rescue_gui
