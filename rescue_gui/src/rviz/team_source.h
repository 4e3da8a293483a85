// Who is on the team, for the panels: the team file a panel names, else the one the RFID-SLAM station was started
// with (~team_file of /station/rfid_slam_station), else the list in the parameter /rescue_gui/robots.
#pragma once

#include <nav_msgs/Odometry.h>
#include <rescue_msgs/McuState.h>
#include <ros/ros.h>

#include <string>
#include <vector>

#include "rescue_common/team.h"
#include "rescue_gui/team.h"

namespace rescue_gui {

struct TeamEntry {
  std::string name;
  AgentKind kind = AgentKind::UNKNOWN;
};

// *error says what was tried when the list is empty or the file is malformed.
inline std::vector<TeamEntry> loadTeam(const std::string& team_file, std::string* error) {
  std::string path = team_file;
  if (path.empty()) ros::param::get("/station/rfid_slam_station/team_file", path);
  std::vector<TeamEntry> out;
  if (!path.empty()) {
    try {
      for (const auto& m : rescue_common::loadTeamFile(path))
        out.push_back(TeamEntry{m.name, kindFromType(rescue_common::toString(m.type))});
      return out;
    } catch (const std::exception& e) {
      if (error) *error = e.what();
    }
  }
  std::vector<std::string> names;
  if (ros::param::get("/rescue_gui/robots", names))
    for (const std::string& n : names)
      out.push_back(TeamEntry{n, n.rfind("lurker", 0) == 0      ? AgentKind::LURKER
                                 : n.rfind("zerg", 0) == 0      ? AgentKind::ZERG
                                 : n.rfind("responder", 0) == 0 ? AgentKind::RESPONDER
                                                                : AgentKind::UNKNOWN});
  if (out.empty() && error && error->empty())
    *error = "no team: set the panel's team file, start the station, or set /rescue_gui/robots";
  return out;
}

// The agent's heartbeat for the panels' Team: its odometry (position, distance travelled) and its MCU state (battery,
// tags left), each a sign of life at the wall time it arrives (the operator's clock, not a paused simulation's).
// The team must outlive the subscribers.
inline std::vector<ros::Subscriber> subscribeTeamFeed(ros::NodeHandle& nh, Team* team, const std::string& name) {
  auto now = [] { return ros::WallTime::now().toSec(); };
  std::vector<ros::Subscriber> subs;
  subs.push_back(
      nh.subscribe<nav_msgs::Odometry>("/" + name + "/odom", 2, [team, name, now](const nav_msgs::OdometryConstPtr& m) {
        team->position(name, now(), m->pose.pose.position.x, m->pose.pose.position.y);
      }));
  subs.push_back(nh.subscribe<rescue_msgs::McuState>("/" + name + "/mcu_state", 2,
                                                     [team, name, now](const rescue_msgs::McuStateConstPtr& m) {
                                                       team->battery(name, now(), m->battery_voltage);
                                                       team->tagsLeft(name, now(), m->tags_remaining);
                                                     }));
  return subs;
}

}  // namespace rescue_gui
