// IncidentCommander's manual map merge as an rviz tool (shortcut l): drag on the map to move the selected robot's map
// (its trajectory, scans and tags, all anchored at its entry pose) by the drag; Shift+drag turns it about the robot's
// current position by the angle the drag sweeps around it. Sends rescue_msgs/MapAlignment (the new entry pose,
// manual) to the RFID-SLAM station, which re-optimises: tags the robot shares with others pull against the move
// (the automatic merge). The current entry pose comes from the station's rfid_graph (its START vertex).
#pragma once

#include <ros/ros.h>
#include <rescue_msgs/RfidGraph.h>
#include <rviz/tool.h>

#include <Eigen/Core>

#include "rescue_gui/map_tools.h"

namespace rescue_gui {

class AlignMapTool : public rviz::Tool {
  Q_OBJECT
 public:
  AlignMapTool();
  void onInitialize() override;
  void activate() override {}
  void deactivate() override { dragging_ = false; }
  int processMouseEvent(rviz::ViewportMouseEvent& event) override;

 private:
  ros::NodeHandle nh_;
  ros::Publisher pub_;
  ros::Subscriber graph_sub_;
  rescue_msgs::RfidGraphConstPtr graph_;
  bool dragging_ = false, rotate_ = false;
  Eigen::Vector2d from_ = Eigen::Vector2d::Zero();
};

}  // namespace rescue_gui
