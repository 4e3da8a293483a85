#include "rescue_gui/team.h"

#include <algorithm>
#include <cctype>

namespace rescue_gui {

std::string kindName(AgentKind k) {
  switch (k) {
    case AgentKind::ZERG: return "Zerg";
    case AgentKind::LURKER: return "Lurker";
    case AgentKind::RESPONDER: return "responder";
    default: return "unknown";
  }
}

std::string modeName(AgentMode m) {
  switch (m) {
    case AgentMode::EXPLORING: return "exploring";
    case AgentMode::GOING_TO_TARGET: return "going to target";
    case AgentMode::TELEOPERATED: return "teleoperated";
    case AgentMode::STOPPED: return "stopped";
    default: return "lost";
  }
}

AgentKind kindFromType(const std::string& type) {
  std::string t = type;
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  if (t == "zerg") return AgentKind::ZERG;
  if (t == "lurker") return AgentKind::LURKER;
  if (t == "pedestrian" || t == "responder" || t == "human") return AgentKind::RESPONDER;
  return AgentKind::UNKNOWN;
}

void Team::addAgent(const std::string& name, AgentKind kind) {
  if (agents_.count(name)) {
    agents_[name].kind = kind;
    return;
  }
  AgentStatus s;
  s.name = name;
  s.kind = kind;
  agents_[name] = s;
  order_.push_back(name);
}

AgentStatus* Team::get(const std::string& name) {
  auto it = agents_.find(name);
  return it == agents_.end() ? nullptr : &it->second;
}

const AgentStatus* Team::find(const std::string& name) const {
  auto it = agents_.find(name);
  return it == agents_.end() ? nullptr : &it->second;
}

std::vector<std::string> Team::names() const { return order_; }

bool Team::heard(const std::string& name, double t) {
  AgentStatus* a = get(name);
  if (!a || !std::isfinite(t)) return false;
  a->last_message = std::max(a->last_message, t);
  return true;
}

bool Team::position(const std::string& name, double t, double x, double y) {
  AgentStatus* a = get(name);
  if (!a || !std::isfinite(x) || !std::isfinite(y) || !heard(name, t)) return false;
  if (a->have_position) {
    const double step = std::hypot(x - a->x, y - a->y);
    if (step <= options_.max_step) a->distance_m += step;
  }
  a->x = x, a->y = y, a->have_position = true;
  return true;
}

bool Team::battery(const std::string& name, double t, double volts) {
  AgentStatus* a = get(name);
  if (!a || !std::isfinite(volts) || !heard(name, t)) return false;
  a->battery_v = volts;
  return true;
}

bool Team::tagsLeft(const std::string& name, double t, int tags) {
  AgentStatus* a = get(name);
  if (!a || tags < 0 || !heard(name, t)) return false;
  a->tags_left = tags;
  return true;
}

bool Team::setMode(const std::string& name, AgentMode mode) {
  AgentStatus* a = get(name);
  if (!a || mode == AgentMode::LOST) return false;
  a->mode = mode;
  return true;
}

double Team::age(const std::string& name, double now) const {
  const AgentStatus* a = find(name);
  if (!a || !std::isfinite(a->last_message)) return std::numeric_limits<double>::infinity();
  return std::max(0.0, now - a->last_message);
}

bool Team::stale(const std::string& name, double now) const { return age(name, now) > options_.stale_after; }

AgentMode Team::displayedMode(const std::string& name, double now) const {
  const AgentStatus* a = find(name);
  if (!a || age(name, now) > options_.lost_after) return AgentMode::LOST;
  return a->mode;
}

}  // namespace rescue_gui
