// RoboGui's driving and IncidentCommander's commands, Qt-free: keyboard teleoperation with a dead-man key, the
// e-stop that stops every robot, robot switching that never leaves the previous robot driving, and the high-level
// commands an operator may give each kind of agent.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "rescue_gui/team.h"

namespace rescue_gui {

struct Velocity {
  double linear = 0.0;   // m/s ahead
  double angular = 0.0;  // rad/s, left positive
  bool isZero() const { return linear == 0.0 && angular == 0.0; }
};

enum class DriveKey { FORWARD, BACKWARD, LEFT, RIGHT, DEADMAN };

struct KeyTeleopOptions {
  double linear_speed = 0.3;   // m/s while forward / backward is held
  double angular_speed = 0.6;  // rad/s while left / right is held
  double key_timeout = 0.5;    // s: keys not seen for this long (focus lost, a release never came) count as released
};

// Keys held now. Nothing drives unless the dead-man key is held too; auto-repeated presses keep a key fresh.
class KeyTeleop {
 public:
  explicit KeyTeleop(const KeyTeleopOptions& o = KeyTeleopOptions()) : o_(o) {}
  void press(DriveKey k, double t);
  void release(DriveKey k, double t);
  void releaseAll() { held_.clear(); }
  Velocity command(double now) const;
  bool driving(double now) const { return !command(now).isZero(); }

 private:
  bool held(DriveKey k, double now) const;
  KeyTeleopOptions o_;
  std::vector<std::pair<DriveKey, double>> held_;  // key, time last pressed (or repeated)
};

// The command post's joypad (a sensor_msgs/Joy stream mapped by rescue_drivers' teleop, dead man included) driving
// the robot selected in RoboGui. A pad that vanishes (unplugged, its driver dead, the stream stalled) goes stale after
// pad_timeout and counts as released, so the selector sends one zero and the robot stops.
class PadTeleop {
 public:
  explicit PadTeleop(double pad_timeout = 0.5) : timeout_(pad_timeout) {}
  // One message of the stream at time t: the dead man held (active) and the velocity it maps to.
  void update(bool active, const Velocity& v, double t);
  Velocity command(double now) const;
  // Seen within the timeout (whether or not the dead man is held).
  bool present(double now) const { return seen_ && now - last_ <= timeout_; }
  // After a switch of robot or an e-stop: if the dead man is held then, nothing drives until it has been let go
  // once, so a held pad never starts the next robot by itself.
  void release() { latched_ = active_; }

 private:
  double timeout_;
  bool seen_ = false, active_ = false, latched_ = false;
  double last_ = 0.0;
  Velocity v_;
};

// What drives the selected robot this tick: the keys while they drive (the operator at the keyboard overrides the
// pad), else the pad.
Velocity operatorCommand(const Velocity& keys, const Velocity& pad);

// Which robot the operator drives and what must be sent when that changes. The panel publishes `send` in order.
struct DriveOrder {
  std::string robot;
  Velocity velocity;
};
class DriveSelector {
 public:
  // Selecting another robot: the previous one gets one zero command and nothing after it.
  std::vector<DriveOrder> select(const std::string& robot);
  const std::string& selected() const { return selected_; }
  // What to send this control tick for the selected robot: the keys' command while driving, one zero when the keys
  // stop (so the robot halts and autonomy may take over), nothing otherwise. While the e-stop is engaged, nothing.
  std::vector<DriveOrder> tick(const Velocity& keys, bool estop);

 private:
  std::string selected_;
  bool was_driving_ = false;
};

// The e-stop: while engaged, every robot's command topics get zeros every tick (their autonomy's commands are
// overridden as fast as they come) and each robot is told STOP once; released only by the operator.
class Estop {
 public:
  void engage() { engaged_ = true, stop_sent_.clear(); }
  void release() { engaged_ = false; }
  bool engaged() const { return engaged_; }
  // Robots that must get a zero command this tick (all of them while engaged).
  std::vector<std::string> zeroTargets(const std::vector<std::string>& robots) const;
  // Robots not yet told STOP since the e-stop was engaged; marks them told.
  std::vector<std::string> stopTargets(const std::vector<std::string>& robots);

 private:
  bool engaged_ = false;
  std::set<std::string> stop_sent_;
};

// The Lurker's tracks are relays (rescue_msgs/LurkerCommand: -1, 0, 1 each): ahead both forward, a turn in place
// one each way, ahead and turning the outer track only.
struct TrackRelays {
  int left = 0, right = 0;
};
TrackRelays lurkerTracks(const Velocity& v);

// IncidentCommander's high-level commands (rescue_msgs/HighLevelCommand: GOTO_POSE 0, BEHAVIOR 1, STOP 2).
enum class Command { EXPLORE, GO_HOME, STOP, CLIMB_STAIRS, GOTO };
struct HighLevel {
  int type = 0;          // rescue_msgs/HighLevelCommand type
  std::string behavior;  // for BEHAVIOR
};
std::string commandName(Command c);
// The message for a command to an agent of this kind; false and *why when it does not apply (stairs are for the
// Lurker; responders take no commands from the stack).
bool highLevelFor(Command c, AgentKind kind, HighLevel* out, std::string* why);
// The agent's topics, relative to the root: "/<robot>/cmd_vel", "/<robot>/lurker_cmd" (Lurker only, "" otherwise),
// "/<robot>/high_level_command".
struct CommandTopics {
  std::string cmd_vel, lurker_cmd, high_level;
};
CommandTopics commandTopics(const std::string& robot, AgentKind kind);

}  // namespace rescue_gui
