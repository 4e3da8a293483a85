// IncidentCommander's map editing as an rviz tool (shortcut e): drag a rectangle on the ground plane to mark it
// blocked (left button), free (Shift) or a hazard (Ctrl); a right click removes the annotation under the cursor.
// Each edit is a call of the station's "edit_map" service (rescue_msgs/EditMap, rescue_mapping/MapAnnotations) on
// a thread of its own; the tool shows the answer in rviz's status bar. The robots' planners see the marks through
// their local costmaps.
#pragma once

#include <atomic>
#include <mutex>
#include <vector>

#include <ros/ros.h>
#include <rescue_msgs/MapAnnotationArray.h>
#include <rviz/tool.h>

namespace rviz {
class StringProperty;
}

namespace rescue_gui {

class EditMapTool : public rviz::Tool {
  Q_OBJECT
 public:
  EditMapTool();
  void onInitialize() override;
  void activate() override {}
  void deactivate() override { dragging_ = false; }
  int processMouseEvent(rviz::ViewportMouseEvent& event) override;
  // For the tests: the last answer ("" while a call runs).
  QString lastResult() const;

 private:
  void call(int action, int type, double x0, double y0, double x1, double y1, uint32_t id);
  ros::NodeHandle nh_;
  rviz::StringProperty* service_ = nullptr;
  ros::Subscriber sub_;
  rescue_msgs::MapAnnotationArrayConstPtr annotations_;
  bool dragging_ = false;
  double x0_ = 0.0, y0_ = 0.0;
  int drag_type_ = 0;
  mutable std::mutex result_mutex_;
  QString result_;
};

}  // namespace rescue_gui
