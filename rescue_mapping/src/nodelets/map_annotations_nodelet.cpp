// The station's store of operators' map annotations (rescue_mapping/map_annotations.h): the "edit_map" service
// (rescue_msgs/EditMap: add, remove, clear; IncidentCommander's EditMap tool calls it) and, latched, every
// annotation on "map_annotations" (rescue_msgs/MapAnnotationArray, map frame; each robot's LocalGrid burns them into
// its local_costmap) and as rviz markers on "map_annotations/markers" (red blocked, green free, orange hazard).
// Kept in a YAML file (~file) so that a restart of the station loses none.
#include <memory>
#include <mutex>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <rescue_msgs/EditMap.h>
#include <rescue_msgs/MapAnnotationArray.h>

#include "rescue_common/ros_parameters.h"
#include "rescue_mapping/map_annotations.h"
#include "rescue_mapping/node_options.h"

namespace rescue_mapping {

class MapAnnotationsNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    o_ = rescue_common::loadParameters(getPrivateNodeHandle(), mapAnnotationsParameters());
    if (!o_.file.empty()) {
      std::string why;
      if (!store_.load(o_.file, &why)) {
        // Keep the file as it is (an operator may mend it) and start empty in memory, saying so.
        error_ = why;
        NODELET_ERROR("map_annotations: %s; starting with none, the file is left untouched", why.c_str());
        save_ = false;
      } else
        NODELET_INFO("map_annotations: %zu annotations from %s", store_.annotations().size(), o_.file.c_str());
    }
    pub_ = nh.advertise<rescue_msgs::MapAnnotationArray>("map_annotations", 1, true);
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("map_annotations/markers", 1, true);
    srv_ = nh.advertiseService("edit_map", &MapAnnotationsNodelet::onEdit, this);
    diag_.setHardwareID("map_annotations");
    diag_.add("map annotations", this, &MapAnnotationsNodelet::diagnose);
    timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diag_.update(); });
    publish();
  }

 private:
  bool onEdit(rescue_msgs::EditMap::Request& req, rescue_msgs::EditMap::Response& res) {
    std::lock_guard<std::mutex> l(mutex_);
    std::string why;
    res.success = false;
    if (req.action == rescue_msgs::EditMap::Request::ADD) {
      if (!req.annotation.header.frame_id.empty() && req.annotation.header.frame_id != o_.map_frame) {
        why = "annotations are kept in " + o_.map_frame + ", not " + req.annotation.header.frame_id;
      } else {
        Annotation a;
        a.type = req.annotation.type;
        a.label = req.annotation.label;
        a.author = req.annotation.author;
        a.created = ros::Time::now().toSec();
        for (const auto& p : req.annotation.polygon.points) a.polygon.emplace_back(p.x, p.y);
        res.id = store_.add(a, &why);
        res.success = res.id != 0;
      }
    } else if (req.action == rescue_msgs::EditMap::Request::REMOVE) {
      res.success = store_.remove(req.annotation.id, &why);
      res.id = req.annotation.id;
    } else if (req.action == rescue_msgs::EditMap::Request::CLEAR) {
      store_.clear();
      res.success = true;
    } else {
      why = "unknown action " + std::to_string(req.action);
    }
    res.message = res.success ? "ok" : why;
    if (!res.success) {
      ++refused_;
      NODELET_WARN("map_annotations: edit refused: %s", why.c_str());
      return true;
    }
    if (save_ && !o_.file.empty() && !store_.save(o_.file, &why)) {
      error_ = why;
      NODELET_ERROR("map_annotations: %s", why.c_str());
    }
    ++edits_;
    publish();
    return true;
  }

  void publish() {
    rescue_msgs::MapAnnotationArray out;
    out.header.stamp = ros::Time::now();
    out.header.frame_id = o_.map_frame;
    visualization_msgs::MarkerArray ma;
    visualization_msgs::Marker clear;
    clear.action = visualization_msgs::Marker::DELETEALL;
    ma.markers.push_back(clear);
    for (const Annotation& a : store_.annotations()) {
      rescue_msgs::MapAnnotation m;
      m.header = out.header;
      m.header.stamp = ros::Time(std::max(0.0, a.created));  // when it was marked
      m.id = a.id, m.type = static_cast<uint8_t>(a.type), m.label = a.label, m.author = a.author;
      visualization_msgs::Marker line;
      line.header = out.header;
      line.ns = "map_annotations";
      line.id = static_cast<int>(a.id);
      line.type = visualization_msgs::Marker::LINE_STRIP;
      line.scale.x = 0.1;
      line.pose.orientation.w = 1.0;
      line.color.a = 1.0;
      line.color.r = a.type == ANNOTATION_FREE ? 0.1f : 1.0f;
      line.color.g = a.type == ANNOTATION_FREE ? 0.9f : a.type == ANNOTATION_HAZARD ? 0.55f : 0.0f;
      for (const auto& p : a.polygon) {
        geometry_msgs::Point32 q;
        q.x = static_cast<float>(p.x()), q.y = static_cast<float>(p.y());
        m.polygon.points.push_back(q);
        geometry_msgs::Point r;
        r.x = p.x(), r.y = p.y(), r.z = 0.05;
        line.points.push_back(r);
      }
      line.points.push_back(line.points.front());  // closed
      ma.markers.push_back(line);
      out.annotations.push_back(m);
    }
    pub_.publish(out);
    marker_pub_.publish(ma);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!error_.empty())
      s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, error_);
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, std::to_string(store_.annotations().size()) + " annotations");
    s.add("annotations", store_.annotations().size());
    s.add("edits", edits_);
    s.add("edits refused", refused_);
    s.add("file", o_.file.empty() ? std::string("(memory only)") : o_.file);
  }

  MapAnnotationsNodeOptions o_;
  AnnotationStore store_;
  bool save_ = true;
  std::string error_;
  long edits_ = 0, refused_ = 0;
  std::mutex mutex_;
  ros::Publisher pub_, marker_pub_;
  ros::ServiceServer srv_;
  diagnostic_updater::Updater diag_;
  ros::WallTimer timer_;
};

}  // namespace rescue_mapping

PLUGINLIB_EXPORT_CLASS(rescue_mapping::MapAnnotationsNodelet, nodelet::Nodelet)
