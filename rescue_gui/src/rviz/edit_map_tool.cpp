#include "edit_map_tool.h"

#include <OgrePlane.h>
#include <OgreVector3.h>

#include <pluginlib/class_list_macros.hpp>
#include <rescue_msgs/EditMap.h>
#include <rviz/display_context.h>
#include <rviz/geometry.h>
#include <rviz/properties/string_property.h>
#include <rviz/viewport_mouse_event.h>

#include "async_service.h"
#include "rescue_mapping/map_annotations.h"

namespace rescue_gui {

EditMapTool::EditMapTool() { shortcut_key_ = 'e'; }

void EditMapTool::onInitialize() {
  setName("Edit map");
  service_ = new rviz::StringProperty("Service", "/station/edit_map", "The station's rescue_msgs/EditMap service",
                                      getPropertyContainer());
  sub_ = nh_.subscribe<rescue_msgs::MapAnnotationArray>(
      "/station/map_annotations", 1, [this](const rescue_msgs::MapAnnotationArrayConstPtr& m) { annotations_ = m; });
}

QString EditMapTool::lastResult() const {
  std::lock_guard<std::mutex> l(result_mutex_);
  return result_;
}

void EditMapTool::call(int action, int type, double x0, double y0, double x1, double y1, uint32_t id) {
  rescue_msgs::EditMap srv;
  srv.request.action = static_cast<uint8_t>(action);
  srv.request.annotation.header.frame_id = context_->getFixedFrame().toStdString();
  srv.request.annotation.header.stamp = ros::Time::now();
  srv.request.annotation.type = static_cast<uint8_t>(type);
  srv.request.annotation.id = id;
  srv.request.annotation.author = "IncidentCommander";
  for (const auto& c :
       {std::make_pair(x0, y0), std::make_pair(x1, y0), std::make_pair(x1, y1), std::make_pair(x0, y1)}) {
    geometry_msgs::Point32 p;
    p.x = static_cast<float>(c.first), p.y = static_cast<float>(c.second);
    srv.request.annotation.polygon.points.push_back(p);
  }
  {
    std::lock_guard<std::mutex> l(result_mutex_);
    result_.clear();
  }
  callServiceAsync<rescue_msgs::EditMap, EditMapTool>(
      this, service_->getStdString(), "the map annotation store", srv,
      [](EditMapTool* t, bool called, const rescue_msgs::EditMap& r, const QString& error) {
        const QString result = !called              ? error
                               : r.response.success ? QString("annotation %1: done").arg(r.response.id)
                                                    : QString::fromStdString("refused: " + r.response.message);
        {
          std::lock_guard<std::mutex> l(t->result_mutex_);
          t->result_ = result;
        }
        t->setStatus("Edit map: " + result);
      });
}

int EditMapTool::processMouseEvent(rviz::ViewportMouseEvent& event) {
  Ogre::Vector3 p;
  Ogre::Plane ground(Ogre::Vector3::UNIT_Z, 0.0f);
  const bool on_ground = rviz::getPointOnPlaneFromWindowXY(event.viewport, ground, event.x, event.y, p);
  if (event.leftDown() && on_ground) {
    dragging_ = true;
    x0_ = p.x, y0_ = p.y;
    drag_type_ = event.shift()     ? rescue_mapping::ANNOTATION_FREE
                 : event.control() ? rescue_mapping::ANNOTATION_HAZARD
                                   : rescue_mapping::ANNOTATION_BLOCKED;
    setStatus(QString("Edit map: %1 from (%2, %3)")
                  .arg(rescue_mapping::annotationTypeName(drag_type_))
                  .arg(x0_, 0, 'f', 2)
                  .arg(y0_, 0, 'f', 2));
    return Render;
  }
  if (event.leftUp() && dragging_) {
    dragging_ = false;
    if (!on_ground) {
      setStatus("Edit map: released off the ground plane; nothing marked");
      return Render;
    }
    call(rescue_msgs::EditMap::Request::ADD, drag_type_, std::min(x0_, double(p.x)), std::min(y0_, double(p.y)),
         std::max(x0_, double(p.x)), std::max(y0_, double(p.y)), 0);
    return Render;
  }
  if (event.rightUp() && on_ground) {
    uint32_t id = 0;
    if (annotations_)
      for (const auto& a : annotations_->annotations) {
        std::vector<Eigen::Vector2d> poly;
        for (const auto& q : a.polygon.points) poly.emplace_back(q.x, q.y);
        if (rescue_mapping::insidePolygon(Eigen::Vector2d(p.x, p.y), poly)) id = a.id;
      }
    if (id == 0) {
      std::lock_guard<std::mutex> l(result_mutex_);
      result_ = annotations_ ? QString("no annotation at (%1, %2)").arg(p.x, 0, 'f', 2).arg(p.y, 0, 'f', 2)
                             : QString("no annotations known (is the station's store running?)");
      setStatus("Edit map: " + result_);
    } else
      call(rescue_msgs::EditMap::Request::REMOVE, 0, 0, 0, 0, 0, id);
    return Render;
  }
  if (dragging_ && on_ground)
    setStatus(QString("Edit map: %1 (%2, %3) to (%4, %5); release to mark")
                  .arg(rescue_mapping::annotationTypeName(drag_type_))
                  .arg(x0_, 0, 'f', 2)
                  .arg(y0_, 0, 'f', 2)
                  .arg(p.x, 0, 'f', 2)
                  .arg(p.y, 0, 'f', 2));
  return Render;
}

}  // namespace rescue_gui

PLUGINLIB_EXPORT_CLASS(rescue_gui::EditMapTool, rviz::Tool)
