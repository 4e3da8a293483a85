// IncidentCommander's "Assign target" rviz tool (shortcut t): a click on the ground plane sends the robot selected in
// the panels (OperatorSelection) a HighLevelCommand GOTO_POSE with the clicked point in the map frame, through tf
// when rviz's fixed frame is another. A click with no robot selected, off the ground plane, or where no transform
// to the map exists sends nothing and says why; so does a click outside the station's global grid or on a cell of it
// nobody has seen (a target no robot could plan to), once the grid has arrived.
#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <rviz/tool.h>

namespace rviz {
class StringProperty;
}

namespace rescue_gui {

class TargetTool : public rviz::Tool {
  Q_OBJECT
 public:
  TargetTool();
  void onInitialize() override;
  void activate() override {}
  void deactivate() override {}
  int processMouseEvent(rviz::ViewportMouseEvent& event) override;
  // The clicked point (x, y in rviz's fixed frame) as the command the tool sends; false and *error if it cannot.
  bool sendTarget(double x, double y, std::string* error);

 private:
  ros::NodeHandle nh_;
  rviz::StringProperty* map_frame_ = nullptr;
  ros::Subscriber grid_sub_;
  nav_msgs::OccupancyGridConstPtr grid_;  // the station's global grid (map frame), to refuse clicks off the map
  std::map<std::string, ros::Publisher> pubs_;
};

}  // namespace rescue_gui
