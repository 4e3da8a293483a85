#include "rescue_gui/operator.h"

#include <algorithm>

namespace rescue_gui {

void KeyTeleop::press(DriveKey k, double t) {
  for (auto& h : held_)
    if (h.first == k) {
      h.second = t;
      return;
    }
  held_.emplace_back(k, t);
}

void KeyTeleop::release(DriveKey k, double) {
  held_.erase(std::remove_if(held_.begin(), held_.end(), [k](const auto& h) { return h.first == k; }), held_.end());
}

bool KeyTeleop::held(DriveKey k, double now) const {
  for (const auto& h : held_)
    if (h.first == k) return now - h.second <= o_.key_timeout;
  return false;
}

Velocity KeyTeleop::command(double now) const {
  Velocity v;
  if (!held(DriveKey::DEADMAN, now)) return v;
  v.linear = o_.linear_speed * ((held(DriveKey::FORWARD, now) ? 1 : 0) - (held(DriveKey::BACKWARD, now) ? 1 : 0));
  v.angular = o_.angular_speed * ((held(DriveKey::LEFT, now) ? 1 : 0) - (held(DriveKey::RIGHT, now) ? 1 : 0));
  return v;
}

std::vector<DriveOrder> DriveSelector::select(const std::string& robot) {
  std::vector<DriveOrder> out;
  if (robot == selected_) return out;
  if (!selected_.empty()) out.push_back(DriveOrder{selected_, Velocity()});
  selected_ = robot;
  was_driving_ = false;
  return out;
}

std::vector<DriveOrder> DriveSelector::tick(const Velocity& keys, bool estop) {
  std::vector<DriveOrder> out;
  if (selected_.empty() || estop) {
    was_driving_ = false;
    return out;
  }
  if (!keys.isZero()) {
    out.push_back(DriveOrder{selected_, keys});
    was_driving_ = true;
  } else if (was_driving_) {
    out.push_back(DriveOrder{selected_, Velocity()});
    was_driving_ = false;
  }
  return out;
}

std::vector<std::string> Estop::zeroTargets(const std::vector<std::string>& robots) const {
  return engaged_ ? robots : std::vector<std::string>();
}

std::vector<std::string> Estop::stopTargets(const std::vector<std::string>& robots) {
  std::vector<std::string> out;
  if (!engaged_) return out;
  for (const std::string& r : robots)
    if (stop_sent_.insert(r).second) out.push_back(r);
  return out;
}

void PadTeleop::update(bool active, const Velocity& v, double t) {
  seen_ = true;
  last_ = t;
  active_ = active;
  if (!active) latched_ = false;
  v_ = v;
}

Velocity PadTeleop::command(double now) const {
  if (!active_ || latched_ || !present(now)) return Velocity();
  return v_;
}

Velocity operatorCommand(const Velocity& keys, const Velocity& pad) { return keys.isZero() ? pad : keys; }

TrackRelays lurkerTracks(const Velocity& v) {
  const int ahead = v.linear > 0.0 ? 1 : v.linear < 0.0 ? -1 : 0;
  const int turn = v.angular > 0.0 ? 1 : v.angular < 0.0 ? -1 : 0;  // left positive
  TrackRelays t;
  if (ahead == 0) {
    t.left = -turn, t.right = turn;
  } else {
    t.left = turn > 0 ? 0 : ahead;
    t.right = turn < 0 ? 0 : ahead;
  }
  return t;
}

std::string commandName(Command c) {
  switch (c) {
    case Command::EXPLORE: return "explore";
    case Command::GO_HOME: return "go_home";
    case Command::STOP: return "stop";
    case Command::CLIMB_STAIRS: return "climb_stairs";
    default: return "goto";
  }
}

bool highLevelFor(Command c, AgentKind kind, HighLevel* out, std::string* why) {
  if (kind == AgentKind::RESPONDER || kind == AgentKind::UNKNOWN) {
    if (why) *why = "a " + kindName(kind) + " agent takes no commands from the stack";
    return false;
  }
  if (c == Command::CLIMB_STAIRS && kind != AgentKind::LURKER) {
    if (why) *why = "only a Lurker climbs stairs";
    return false;
  }
  HighLevel h;
  if (c == Command::GOTO)
    h.type = 0;
  else if (c == Command::STOP)
    h.type = 2;
  else
    h.type = 1, h.behavior = commandName(c);
  *out = h;
  return true;
}

CommandTopics commandTopics(const std::string& robot, AgentKind kind) {
  CommandTopics t;
  t.cmd_vel = "/" + robot + "/cmd_vel";
  if (kind == AgentKind::LURKER) t.lurker_cmd = "/" + robot + "/lurker_cmd";
  t.high_level = "/" + robot + "/high_level_command";
  return t;
}

}  // namespace rescue_gui
