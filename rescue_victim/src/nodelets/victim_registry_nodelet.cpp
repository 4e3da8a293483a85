// The station's victim registry (rescue_victim/registry.h): every robot's "/<agent>/victim/detections" are placed in
// the map (by the agent's start and odometry, or tf <agent>/odom -> map), clustered into victims and attached to the
// robot's trajectory as RFID-SLAM corrects it ("<agent>/<corrected_path_topic>", nav_msgs/Path): each corrected path
// moves the agent's victims with the robot's corrected pose at the detection; until a path covers a detection, the
// corrected RFID graph (graph_topic) moves it with the tag the robot read last. Operators confirm or discard
// through the "review_victim" service (rescue_msgs/ReviewVictim). Out: "victims" (rescue_msgs/VictimList, latched,
// map frame: `position` the robots' estimates at detection, `corrected` after RFID-SLAM) and "victims/markers"
// (numbered crosses: red pending, green confirmed, grey discarded). Persisted in SQLite (database) across restarts.
#include <memory>
#include <mutex>

#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2/utils.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <rescue_msgs/ReviewVictim.h>
#include <rescue_msgs/RfidGraph.h>
#include <rescue_msgs/VictimList.h>
#include <rescue_msgs/VictimReport.h>

#include "rescue_common/ros_parameters.h"
#include "rescue_common/team.h"
#include "rescue_victim/node_options.h"
#include "rescue_victim/registry.h"

namespace rescue_victim {

class VictimRegistryNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    o_ = rescue_common::loadParameters(pnh, victimRegistryParameters());
    registry_.reset(new VictimRegistry(o_.registry));
    if (!o_.database.empty()) {
      std::string error;
      if (store_.open(o_.database, registry_.get(), &error))
        NODELET_INFO("victim_registry: %zu victims loaded from %s", registry_->victims().size(), o_.database.c_str());
      else {
        store_error_ = error;
        NODELET_ERROR("victim_registry: %s; victims are kept in memory only", error.c_str());
      }
    }
    if (!o_.team_file.empty())
      for (const auto& m : rescue_common::loadTeamFile(o_.team_file)) {
        Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
        t.translation() = Eigen::Vector3d(m.start.x(), m.start.y(), 0.0);
        t.linear() = Eigen::AngleAxisd(m.start.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
        starts_[m.name] = t;
      }
    tf_.reset(new tf2_ros::Buffer(ros::Duration(30.0)));
    listener_.reset(new tf2_ros::TransformListener(*tf_));
    list_pub_ = nh.advertise<rescue_msgs::VictimList>("victims", 2, true);
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("victims/markers", 2, true);
    for (const std::string& a : o_.agents) {
      subs_.push_back(nh.subscribe(o_.agent_topic_prefix + "/" + a + "/victim/detections", 20,
                                   &VictimRegistryNodelet::onReport, this));
      subs_.push_back(nh.subscribe<nav_msgs::Path>(a + "/" + o_.corrected_path_topic, 2,
                                                   [this, a](const nav_msgs::PathConstPtr& m) { onPath(a, m); }));
    }
    graph_sub_ = nh.subscribe(o_.graph_topic, 2, &VictimRegistryNodelet::onGraph, this);
    review_srv_ = nh.advertiseService("review_victim", &VictimRegistryNodelet::onReview, this);
    diag_.setHardwareID("victim_registry");
    diag_.add("victim registry", this, &VictimRegistryNodelet::diagnose);
    timer_ = nh.createWallTimer(ros::WallDuration(o_.publish_period), [this](const ros::WallTimerEvent&) {
      publish();
      diag_.update();
    });
    publish();
  }

 private:
  static cv::Mat toMat(const sensor_msgs::Image& img) {
    if (img.data.empty()) return cv::Mat();
    try {
      return cv_bridge::toCvCopy(img)->image;
    } catch (const std::exception&) { return cv::Mat(); }
  }

  void onReport(const rescue_msgs::VictimReportConstPtr& r) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++reports_;
    Eigen::Isometry3d map_from_odom;
    if (starts_.count(r->agent)) {
      map_from_odom = starts_[r->agent];  // odometry alone: what RFID-SLAM then corrects
    } else
      try {
        map_from_odom = tf2::transformToEigen(
            tf_->lookupTransform(o_.map_frame, r->position.header.frame_id, r->header.stamp, ros::Duration(0.2)));
      } catch (const tf2::TransformException&) {
        try {  // the latest correction rather than none
          map_from_odom =
              tf2::transformToEigen(tf_->lookupTransform(o_.map_frame, r->position.header.frame_id, ros::Time(0)));
        } catch (const tf2::TransformException& e) {
          ++rejected_;
          last_error_ = std::string("no transform to map: ") + e.what();
          NODELET_WARN_THROTTLE(10.0, "victim_registry: report %s/%u dropped: %s", r->agent.c_str(), r->id, e.what());
          return;
        }
      }
    VictimDetection d;
    d.agent = r->agent;
    d.report_id = r->id;
    d.stamp = r->header.stamp.toSec();
    const Eigen::Vector3d p(r->position.point.x, r->position.point.y, r->position.point.z);
    const Eigen::Vector3d pm = map_from_odom * p;
    d.position = pm.head<2>();
    d.tag_uid = r->tag_uid;
    if (!r->tag_uid.empty()) {
      const Eigen::Vector3d tag =
          map_from_odom * (p - Eigen::Vector3d(r->tag_offset.x, r->tag_offset.y, r->tag_offset.z));
      d.tag_position = tag.head<2>();
      d.tag_offset = d.position - d.tag_position;
    }
    const geometry_msgs::Pose2D& rp = r->robot_pose;
    if (std::isfinite(rp.x) && std::isfinite(rp.y) && std::isfinite(rp.theta)) {
      // The victim in the robot's frame at the detection (the report's position and pose share <agent>/odom).
      const double c = std::cos(rp.theta), s = std::sin(rp.theta), dx = p.x() - rp.x, dy = p.y() - rp.y;
      d.in_robot = Eigen::Vector2d(c * dx + s * dy, -s * dx + c * dy);
    } else
      ++without_pose_;
    d.confidence = r->confidence;
    d.color = toMat(r->color);
    d.thermal = toMat(r->thermal);
    std::string error;
    const uint32_t id = registry_->add(d, &error);
    if (id == 0) {
      ++rejected_;
      last_error_ = error;
      NODELET_WARN_THROTTLE(10.0, "victim_registry: %s", error.c_str());
      return;
    }
    if (store_.isOpen() && !store_.saveDetection(id, registry_->find(id)->detections.back(), &error)) {
      store_error_ = error;
      NODELET_ERROR_THROTTLE(10.0, "victim_registry: %s", error.c_str());
    }
    dirty_ = true;
  }

  void onGraph(const rescue_msgs::RfidGraphConstPtr& g) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::map<std::string, Eigen::Vector2d> tags;
    for (const auto& n : g->nodes)
      if (n.type == rescue_msgs::RfidNode::RFID && std::isfinite(n.pose.x) && std::isfinite(n.pose.y))
        tags[n.uid] = Eigen::Vector2d(n.pose.x, n.pose.y);
    registry_->setTagPositions(tags);
    graph_updates_++;
    dirty_ = true;
  }

  void onPath(const std::string& agent, const nav_msgs::PathConstPtr& m) {
    Trajectory t;
    t.stamps.reserve(m->poses.size());
    t.poses.reserve(m->poses.size());
    for (const auto& ps : m->poses) {
      const double stamp = ps.header.stamp.toSec(), yaw = tf2::getYaw(ps.pose.orientation);
      const Eigen::Vector3d pose(ps.pose.position.x, ps.pose.position.y, yaw);
      // Only finite poses in ascending time: a corrupt or reordered sample is dropped, the rest still serves.
      if (!pose.allFinite() || (!t.stamps.empty() && stamp <= t.stamps.back())) {
        ++bad_path_poses_;
        continue;
      }
      t.stamps.push_back(stamp);
      t.poses.push_back(pose);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    registry_->setTrajectory(agent, t);
    ++path_updates_;
    dirty_ = true;
  }

  bool onReview(rescue_msgs::ReviewVictim::Request& req, rescue_msgs::ReviewVictim::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    uint32_t id = req.id;
    if (!req.agent.empty()) {
      // A robot's report id: the victim holding that report.
      id = 0;
      for (const Victim& v : registry_->victims())
        for (const VictimDetection& d : v.detections)
          if (d.agent == req.agent && d.report_id == req.id) id = v.id;
    }
    std::string error;
    if (id == 0 && !req.agent.empty())
      error = "no victim holds report " + req.agent + "/" + std::to_string(req.id);
    else if (registry_->review(id, req.action, req.note, &error)) {
      // Not acknowledged before it is stored: with a store that fails, the review stands in memory but the caller
      // hears that it is not durable.
      if (store_.isOpen() && !store_.saveReview(*registry_->find(id), ros::Time::now().toSec(), &error)) {
        NODELET_ERROR("victim_registry: review of victim %u not stored: %s", id, error.c_str());
        res.success = false;
        res.report = toMsg(*registry_->find(id));
        res.message = "victim " + std::to_string(id) + " reviewed but not stored: " + error;
        dirty_ = true;
        publishLocked();
        return true;
      }
      res.success = true;
      res.report = toMsg(*registry_->find(id));
      res.message = "victim " + std::to_string(id) + (req.action == 1 ? " confirmed" : " discarded");
      dirty_ = true;
      publishLocked();
      return true;
    }
    res.success = false;
    res.message = error;
    return true;
  }

  rescue_msgs::VictimReport toMsg(const Victim& v) const {
    rescue_msgs::VictimReport r;
    r.header.frame_id = o_.map_frame;
    r.header.stamp = ros::Time(v.firstSeen());
    r.id = v.id;
    r.agent = v.detections.empty() ? "" : v.detections.front().agent;
    r.agents = v.agents();
    r.position.header = r.header;
    r.position.point.x = v.position.x(), r.position.point.y = v.position.y();
    r.corrected.header = r.header;
    r.corrected.point.x = v.corrected.x(), r.corrected.point.y = v.corrected.y();
    r.confidence = static_cast<float>(v.confidence);
    r.state = static_cast<uint8_t>(v.state);
    r.note = v.note;
    r.detections = static_cast<uint32_t>(v.detections.size());
    if (!v.detections.empty()) {
      const VictimDetection& b = v.detections[v.best];
      r.tag_uid = b.tag_uid;
      r.tag_offset.x = b.tag_offset.x(), r.tag_offset.y = b.tag_offset.y();
      double best = -1.0;
      for (const VictimDetection& d : v.detections)
        if (!d.color.empty() && d.confidence > best) {
          best = d.confidence;
          r.color = *cv_bridge::CvImage(r.header, sensor_msgs::image_encodings::BGR8, d.color).toImageMsg();
          if (!d.thermal.empty())
            r.thermal = *cv_bridge::CvImage(r.header, sensor_msgs::image_encodings::MONO8, d.thermal).toImageMsg();
        }
    }
    return r;
  }

  void publish() {
    std::lock_guard<std::mutex> lock(mutex_);
    publishLocked();
  }
  void publishLocked() {
    if (!dirty_ && published_once_) return;
    dirty_ = false;
    published_once_ = true;
    rescue_msgs::VictimListPtr list(new rescue_msgs::VictimList);
    list->header.frame_id = o_.map_frame;
    list->header.stamp = ros::Time::now();
    visualization_msgs::MarkerArray markers;
    visualization_msgs::Marker clear;
    clear.action = visualization_msgs::Marker::DELETEALL;
    markers.markers.push_back(clear);
    for (const Victim& v : registry_->victims()) {
      list->victims.push_back(toMsg(v));
      visualization_msgs::Marker cross;
      cross.header = list->header;
      cross.ns = "victims";
      cross.id = static_cast<int>(v.id);
      cross.type = visualization_msgs::Marker::LINE_LIST;
      cross.scale.x = 0.12;
      cross.pose.orientation.w = 1.0;
      cross.color.a = 1.0;
      cross.color.r = v.state == VICTIM_CONFIRMED ? 0.1f : v.state == VICTIM_DISCARDED ? 0.5f : 1.0f;
      cross.color.g = v.state == VICTIM_CONFIRMED ? 0.8f : v.state == VICTIM_DISCARDED ? 0.5f : 0.0f;
      cross.color.b = v.state == VICTIM_DISCARDED ? 0.5f : 0.0f;
      const double s = 0.4;
      for (int k = 0; k < 2; ++k) {
        geometry_msgs::Point a, b;
        a.x = v.corrected.x() - s, a.y = v.corrected.y() + (k ? s : -s), a.z = 0.1;
        b.x = v.corrected.x() + s, b.y = v.corrected.y() + (k ? -s : s), b.z = 0.1;
        cross.points.push_back(a);
        cross.points.push_back(b);
      }
      markers.markers.push_back(cross);
      visualization_msgs::Marker label = cross;
      label.ns = "victim_ids";
      label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      label.points.clear();
      label.scale.z = 0.6;
      label.pose.position.x = v.corrected.x(), label.pose.position.y = v.corrected.y() + 0.7,
      label.pose.position.z = 0.5;
      label.text = std::to_string(v.id);
      markers.markers.push_back(label);
    }
    list_pub_.publish(list);
    marker_pub_.publish(markers);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    int pending = 0;
    for (const Victim& v : registry_->victims()) pending += v.state == VICTIM_PENDING;
    if (!store_error_.empty())
      s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, store_error_);
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, std::to_string(registry_->victims().size()) + " victims");
    s.add("victims", registry_->victims().size());
    s.add("pending review", pending);
    s.add("reports", reports_);
    s.add("reports rejected", rejected_);
    s.add("last rejection", last_error_);
    s.add("RFID graph updates", graph_updates_);
    s.add("corrected path updates", path_updates_);
    s.add("path poses dropped (non-finite or out of order)", bad_path_poses_);
    s.add("reports without the robot's pose (tag attachment only)", without_pose_);
    size_t detections = 0, on_trajectory = 0;
    for (const Victim& v : registry_->victims()) detections += v.detections.size(), on_trajectory += v.on_trajectory;
    s.add("detections placed along a corrected trajectory",
          std::to_string(on_trajectory) + " of " + std::to_string(detections));
    s.add("database", o_.database.empty() ? std::string("(memory only)") : o_.database);
  }

  VictimRegistryNodeOptions o_;
  std::unique_ptr<VictimRegistry> registry_;
  std::map<std::string, Eigen::Isometry3d> starts_;  // map <- <agent>/odom at the start (team file)
  VictimStore store_;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
  ros::Publisher list_pub_, marker_pub_;
  std::vector<ros::Subscriber> subs_;
  ros::Subscriber graph_sub_;
  ros::ServiceServer review_srv_;
  diagnostic_updater::Updater diag_;
  ros::WallTimer timer_;
  std::mutex mutex_;
  bool dirty_ = true, published_once_ = false;
  std::string store_error_, last_error_;
  long reports_ = 0, rejected_ = 0, graph_updates_ = 0, path_updates_ = 0, bad_path_poses_ = 0, without_pose_ = 0;
};

}  // namespace rescue_victim

PLUGINLIB_EXPORT_CLASS(rescue_victim::VictimRegistryNodelet, nodelet::Nodelet)
