#include "align_map_tool.h"

#include <OgrePlane.h>
#include <OgreVector3.h>
#include <cmath>

#include <pluginlib/class_list_macros.hpp>
#include <rescue_msgs/MapAlignment.h>
#include <rviz/display_context.h>
#include <rviz/frame_manager.h>
#include <rviz/geometry.h>
#include <rviz/viewport_mouse_event.h>
#include <tf2_ros/buffer.h>

#include "operator_selection.h"

namespace rescue_gui {

AlignMapTool::AlignMapTool() { shortcut_key_ = 'l'; }

void AlignMapTool::onInitialize() {
  setName("Align map");
  pub_ = nh_.advertise<rescue_msgs::MapAlignment>("/station/map_alignment", 5);
  graph_sub_ = nh_.subscribe<rescue_msgs::RfidGraph>("/station/rfid_graph", 1,
                                                     [this](const rescue_msgs::RfidGraphConstPtr& g) { graph_ = g; });
}

int AlignMapTool::processMouseEvent(rviz::ViewportMouseEvent& event) {
  Ogre::Vector3 p;
  Ogre::Plane ground(Ogre::Vector3::UNIT_Z, 0.0f);
  const bool on_ground = rviz::getPointOnPlaneFromWindowXY(event.viewport, ground, event.x, event.y, p);
  const std::string robot = OperatorSelection::instance().robot().toStdString();
  if (event.leftDown() && on_ground) {
    if (robot.empty()) {
      setStatus("Align map: select a robot first (IncidentCommander's team list or RoboGui)");
      return Render;
    }
    dragging_ = true;
    rotate_ = event.shift();
    from_ = Eigen::Vector2d(p.x, p.y);
    setStatus(QString("Align map: %1 %2").arg(rotate_ ? "turning" : "moving").arg(QString::fromStdString(robot)));
    return Render;
  }
  if (!event.leftUp() || !dragging_) return Render;
  dragging_ = false;
  if (!on_ground) {
    setStatus("Align map: released off the ground plane; nothing changed");
    return Render;
  }
  // The robot's entry pose as the station has it: the START vertex of its chain.
  const rescue_msgs::RfidNode* start = nullptr;
  if (graph_)
    for (const auto& n : graph_->nodes)
      if (n.type == rescue_msgs::RfidNode::START && n.uid == "start/" + robot) start = &n;
  if (!start) {
    setStatus(QString::fromStdString("Align map: the station's graph has no start of " + robot + " yet"));
    return Render;
  }
  const Eigen::Vector3d s(start->pose.x, start->pose.y, start->pose.theta);
  Eigen::Vector2d pivot = s.head<2>();
  try {  // turn about where the robot is now
    const auto t =
        context_->getFrameManager()->getTF2BufferPtr()->lookupTransform("map", robot + "/base_link", ros::Time(0));
    pivot = Eigen::Vector2d(t.transform.translation.x, t.transform.translation.y);
  } catch (const std::exception&) {  // no pose: about its entry
  }
  const Eigen::Vector3d n = alignedStart(s, from_, Eigen::Vector2d(p.x, p.y), rotate_, pivot);
  rescue_msgs::MapAlignment m;
  m.header.stamp = ros::Time::now();
  m.header.frame_id = "map";
  m.robot = robot;
  m.map_from_robot.x = n.x(), m.map_from_robot.y = n.y(), m.map_from_robot.theta = n.z();
  m.manual = true;
  pub_.publish(m);
  setStatus(QString("Align map: %1's map to (%2, %3, %4 deg)")
                .arg(QString::fromStdString(robot))
                .arg(n.x(), 0, 'f', 2)
                .arg(n.y(), 0, 'f', 2)
                .arg(n.z() * 180.0 / M_PI, 0, 'f', 1));
  return Render;
}

}  // namespace rescue_gui

PLUGINLIB_EXPORT_CLASS(rescue_gui::AlignMapTool, rviz::Tool)
