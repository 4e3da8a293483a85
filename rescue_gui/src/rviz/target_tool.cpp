#include "target_tool.h"

#include <OgrePlane.h>
#include <cmath>
#include <cstdio>
#include <OgreVector3.h>

#include <geometry_msgs/PoseStamped.h>
#include <pluginlib/class_list_macros.hpp>
#include <rescue_msgs/HighLevelCommand.h>
#include <rviz/display_context.h>
#include <rviz/frame_manager.h>
#include <rviz/geometry.h>
#include <rviz/properties/string_property.h>
#include <rviz/viewport_mouse_event.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>

#include "operator_selection.h"

namespace rescue_gui {

TargetTool::TargetTool() { shortcut_key_ = 't'; }  // 'g' is rviz's 2D Nav Goal

void TargetTool::onInitialize() {
  setName("Assign target");
  map_frame_ = new rviz::StringProperty("Map frame", "map", "The frame targets are sent in", getPropertyContainer());
  grid_sub_ = nh_.subscribe<nav_msgs::OccupancyGrid>("/station/global_grid", 1,
                                                     [this](const nav_msgs::OccupancyGridConstPtr& g) { grid_ = g; });
}

bool TargetTool::sendTarget(double x, double y, std::string* error) {
  const std::string robot = OperatorSelection::instance().robot().toStdString();
  if (robot.empty()) {
    *error = "select a robot first (IncidentCommander's team list or RoboGui)";
    return false;
  }
  geometry_msgs::PoseStamped p;
  p.header.frame_id = context_->getFixedFrame().toStdString();
  p.header.stamp = ros::Time(0);
  p.pose.position.x = x, p.pose.position.y = y;
  p.pose.orientation.w = 1.0;
  const std::string map = map_frame_->getStdString();
  if (p.header.frame_id != map) {
    try {
      p = context_->getFrameManager()->getTF2BufferPtr()->transform(p, map, ros::Duration(0.1));
    } catch (const std::exception& e) {
      *error = "no transform from " + p.header.frame_id + " to " + map + ": " + e.what();
      return false;
    }
  }
  if (grid_ && grid_->info.resolution > 0.0f && grid_->header.frame_id == map) {
    // Off the map: outside the global grid, or on a cell no robot has seen.
    const auto& info = grid_->info;
    const int i = static_cast<int>(std::floor((p.pose.position.x - info.origin.position.x) / info.resolution));
    const int j = static_cast<int>(std::floor((p.pose.position.y - info.origin.position.y) / info.resolution));
    const bool inside = i >= 0 && j >= 0 && i < int(info.width) && j < int(info.height) &&
                        grid_->data.size() == size_t(info.width) * info.height;
    if (!inside || grid_->data[size_t(j) * info.width + i] < 0) {
      char buf[96];
      std::snprintf(buf, sizeof(buf), "(%.2f, %.2f) is %s the station's map", p.pose.position.x, p.pose.position.y,
                    inside ? "on an unexplored cell of" : "outside");
      *error = buf;
      return false;
    }
  }
  p.header.stamp = ros::Time::now();
  rescue_msgs::HighLevelCommand c;
  c.header.stamp = p.header.stamp;
  c.robot = robot;
  c.type = rescue_msgs::HighLevelCommand::GOTO_POSE;
  c.target = p;
  auto it = pubs_.find(robot);
  if (it == pubs_.end())
    it =
        pubs_.emplace(robot, nh_.advertise<rescue_msgs::HighLevelCommand>("/" + robot + "/high_level_command", 5, true))
            .first;
  it->second.publish(c);
  OperatorSelection::instance().reportTarget(QString::fromStdString(robot), p.pose.position.x, p.pose.position.y, "");
  return true;
}

int TargetTool::processMouseEvent(rviz::ViewportMouseEvent& event) {
  if (!event.leftUp()) return Render;
  Ogre::Vector3 point;
  Ogre::Plane ground(Ogre::Vector3::UNIT_Z, 0.0f);
  std::string error;
  if (!rviz::getPointOnPlaneFromWindowXY(event.viewport, ground, event.x, event.y, point))
    error = "the click is not on the ground plane";
  else
    sendTarget(point.x, point.y, &error);
  if (!error.empty()) {
    setStatus(QString::fromStdString("target not sent: " + error));
    OperatorSelection::instance().reportTarget(OperatorSelection::instance().robot(), point.x, point.y,
                                               QString::fromStdString(error));
  } else
    setStatus(QString("target sent to %1").arg(OperatorSelection::instance().robot()));
  return Render | Finished;
}

}  // namespace rescue_gui

PLUGINLIB_EXPORT_CLASS(rescue_gui::TargetTool, rviz::Tool)
