// One robot's topological map (thesis 6.3; rescue_explore/topological_map.h, RobotTopoMap): each change of the tag
// the robot reads ("rfid/detections") adds an edge; teammates' maps ("/<mate>/topo_graph") are merged while the radio
// links them. Out: "topo_graph" (rescue_msgs/RfidGraph, latched, frame: this robot's odom; edges: one per
// measurement, displacement in north-aligned axes), "robot_rfid_position" (the tag the robot is at, for the
// monitoring agent), "topo_graph/markers" for rviz. Teammates without a shared map frame ([A25]): the robot publishes
// "tag_relative_pose" (its last tag and its displacement since) and places each teammate's through its own position of
// that tag, out on "teammates" (rescue_msgs/TeammatePose, this robot's odom frame) for the explorer.
#include <memory>
#include <mutex>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <rescue_msgs/RadioLinks.h>
#include <rescue_msgs/RfidDetection.h>
#include <rescue_msgs/RfidGraph.h>
#include <rescue_msgs/RobotRfidPosition.h>
#include <rescue_msgs/TagRelativePose.h>
#include <rescue_msgs/TeammatePose.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_common/team.h"
#include "rescue_explore/node_options.h"
#include "rescue_explore/topological_map.h"
#include "topo_graph_message.h"

namespace rescue_explore {

class TopoMapNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    o_ = rescue_common::loadParameters(pnh, topoMapParameters());
    const std::string prefix = rescue_common::tfPrefix(pnh, nh.getNamespace());
    agent_ = prefix.empty() ? std::string("robot") : prefix;
    odom_frame_ = rescue_common::prefixedFrame(prefix, o_.odom_frame);
    base_frame_ = rescue_common::prefixedFrame(prefix, o_.base_frame);
    RobotTopoMapOptions mo = o_.map;
    if (!o_.team_file.empty()) {
      const auto team = rescue_common::loadTeamFile(o_.team_file);
      const auto* me = rescue_common::findMember(team, agent_);
      if (!me) throw std::runtime_error("topo_map: " + agent_ + " is not in the team file " + o_.team_file);
      mo.odom_heading = me->start.z();
    }
    map_.reset(new RobotTopoMap(agent_, mo));
    if (!o_.team_file.empty()) {
      // The teammates' starts (the team file's entry points): their maps join this one before any shared tag.
      const auto team = rescue_common::loadTeamFile(o_.team_file);
      const auto* me = rescue_common::findMember(team, agent_);
      for (const auto& mate : o_.teammates)
        if (const auto* m = rescue_common::findMember(team, mate); m && mate != agent_)
          map_->addTeammateStart(mate, Eigen::Vector2d(m->start.x() - me->start.x(), m->start.y() - me->start.y()));
    }
    tf_buffer_.reset(new tf2_ros::Buffer);
    tf_listener_.reset(new tf2_ros::TransformListener(*tf_buffer_));
    graph_pub_ = nh.advertise<rescue_msgs::RfidGraph>("topo_graph", 2, true);
    position_pub_ = nh.advertise<rescue_msgs::RobotRfidPosition>("robot_rfid_position", 10);
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("topo_graph/markers", 2);
    relative_pub_ = nh.advertise<rescue_msgs::TagRelativePose>("tag_relative_pose", 5);
    teammates_pub_ = nh.advertise<rescue_msgs::TeammatePose>("teammates", 10);
    det_sub_ = nh.subscribe("rfid/detections", 50, &TopoMapNodelet::onDetection, this);
    for (const auto& mate : o_.teammates) {
      if (mate == agent_) continue;
      mate_subs_.push_back(nh.subscribe<rescue_msgs::RfidGraph>(
          "/" + mate + "/topo_graph", 2,
          [this, mate](const rescue_msgs::RfidGraph::ConstPtr& g) { onTeammate(mate, *g); }));
      mate_subs_.push_back(nh.subscribe<rescue_msgs::TagRelativePose>(
          "/" + mate + "/tag_relative_pose", 5,
          [this, mate](const rescue_msgs::TagRelativePose::ConstPtr& m) { onTeammatePose(mate, *m); }));
    }
    if (!o_.radio_links_topic.empty())
      radio_sub_ = nh.subscribe(o_.radio_links_topic, 5, &TopoMapNodelet::onRadio, this);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(agent_);
    diagnostics_->add("topological map", this, &TopoMapNodelet::diagnose);
    timer_ = nh.createWallTimer(ros::WallDuration(o_.publish_period), [this](const ros::WallTimerEvent&) {
      publish();
      diagnostics_->update();
    });
    NODELET_INFO("topo_map: %s, merging %zu teammates' maps%s", agent_.c_str(), mate_subs_.size(),
                 o_.radio_links_topic.empty() ? "" : (" while " + o_.radio_links_topic + " links them").c_str());
  }

 private:
  bool poseAt(const ros::Time& at, Eigen::Vector2d* xy) {
    for (const ros::Time& t : {at, ros::Time(0)}) {
      try {
        const auto tr = tf_buffer_->lookupTransform(odom_frame_, base_frame_, t);
        *xy = Eigen::Vector2d(tr.transform.translation.x, tr.transform.translation.y);
        return xy->allFinite();
      } catch (const tf2::TransformException&) {}
    }
    return false;
  }

  void onDetection(const rescue_msgs::RfidDetection::ConstPtr& d) {
    Eigen::Vector2d xy;
    bool ok = !d->uid.empty();
    if (ok && d->header.frame_id == odom_frame_) {
      xy = Eigen::Vector2d(d->pose.pose.position.x, d->pose.pose.position.y);
      ok = xy.allFinite();
    } else if (ok) {
      ok = poseAt(d->header.stamp, &xy);
    }
    std::lock_guard<std::mutex> l(mutex_);
    if (!ok) {
      ++bad_detections_;
      return;
    }
    if (!started_) {
      // The start vertex: where the robot stands at its first read is not its start; take the odom origin, which
      // is where the robot's odometry began.
      map_->setStart(Eigen::Vector2d::Zero());
      started_ = true;
    }
    if (map_->read(d->uid, xy)) {
      changed_ = true;
      rescue_msgs::RobotRfidPosition p;
      p.header.stamp = d->header.stamp;
      p.robot = agent_;
      p.uid = d->uid;
      position_pub_.publish(p);
    }
  }

  void onRadio(const rescue_msgs::RadioLinks::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    linked_.clear();
    for (const auto& link : m->links) {
      if (!link.connected) continue;
      if (link.a == agent_) linked_.insert(link.b);
      if (link.b == agent_) linked_.insert(link.a);
    }
    have_radio_ = true;
  }

  void onTeammate(const std::string& mate, const rescue_msgs::RfidGraph& g) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!o_.radio_links_topic.empty() && (!have_radio_ || !linked_.count(mate))) {
      ++out_of_range_;
      return;
    }
    const int added = map_->merge(fromGraphMessage(g, &refused_edges_));
    merged_ += added;
    if (added > 0) changed_ = true;
  }

  void onTeammatePose(const std::string& mate, const rescue_msgs::TagRelativePose& m) {
    rescue_msgs::TeammatePose out;
    {
      std::lock_guard<std::mutex> l(mutex_);
      if (!o_.radio_links_topic.empty() && (!have_radio_ || !linked_.count(mate))) return;
      const auto at = map_->placeTeammate(m.uid, Eigen::Vector2d(m.displacement.x, m.displacement.y));
      if (!at) {
        ++unplaced_;  // its last tag is not (yet) in this robot's map
        return;
      }
      ++placed_;
      out.header.stamp = m.header.stamp;
      out.header.frame_id = odom_frame_;
      out.robot = mate;
      out.pose_in_my_frame.x = at->x();
      out.pose_in_my_frame.y = at->y();
      out.displacement = m.displacement;
    }
    teammates_pub_.publish(out);
  }

  void publish() {
    rescue_msgs::TagRelativePose relative;
    Eigen::Vector2d now_xy;
    const bool have_pose = poseAt(ros::Time(0), &now_xy);
    rescue_msgs::RfidGraph g;
    visualization_msgs::MarkerArray ma;
    rescue_msgs::RobotRfidPosition at;
    {
      std::lock_guard<std::mutex> l(mutex_);
      g.header.stamp = ros::Time::now();
      g.header.frame_id = odom_frame_;
      const auto positions = map_->positions();
      for (const auto& [id, kind] : map_->map().vertices()) {
        rescue_msgs::RfidNode n;
        n.uid = id;
        n.type = kind == VertexKind::START
                     ? rescue_msgs::RfidNode::START
                     : (kind == VertexKind::VICTIM ? rescue_msgs::RfidNode::VICTIM : rescue_msgs::RfidNode::RFID);
        const auto p = positions.find(id);
        if (p == positions.end()) {
          n.pose.x = n.pose.y = std::numeric_limits<double>::quiet_NaN();  // not connected to this robot's part
        } else {
          n.pose.x = p->second.x();
          n.pose.y = p->second.y();
        }
        g.nodes.push_back(n);
      }
      for (const auto& [key, m] : map_->map().measurements()) {
        rescue_msgs::RfidEdge e;
        // Keys are "<source>/<serial>": the source goes out as the agent, the serial as the counter.
        const auto slash = key.rfind('/');
        const std::string serial = slash == std::string::npos ? "" : key.substr(slash + 1);
        if (serial.empty() || serial.find_first_not_of("0123456789") != std::string::npos) continue;
        e.agent = key.substr(0, slash);
        e.counter = static_cast<uint32_t>(std::stoul(serial));
        e.from_uid = m.from;
        e.to_uid = m.to;
        e.displacement.x = m.displacement.x();
        e.displacement.y = m.displacement.y();
        e.covariance = {m.covariance(0, 0), m.covariance(0, 1), 0, m.covariance(1, 0), m.covariance(1, 1), 0, 0, 0, 1};
        e.kind = rescue_msgs::RfidEdge::ODOMETRY;
        g.edges.push_back(e);
      }
      // rviz: vertices (tags yellow, starts green) and merged edges.
      visualization_msgs::Marker nodes, edges;
      nodes.header = edges.header = g.header;
      nodes.ns = agent_ + "/topo_vertices";
      edges.ns = agent_ + "/topo_edges";
      nodes.type = visualization_msgs::Marker::SPHERE_LIST;
      edges.type = visualization_msgs::Marker::LINE_LIST;
      nodes.pose.orientation.w = edges.pose.orientation.w = 1.0;
      nodes.scale.x = nodes.scale.y = nodes.scale.z = 0.12;
      edges.scale.x = 0.02;
      edges.color.r = 0.9, edges.color.g = 0.9, edges.color.b = 0.2, edges.color.a = 0.8;
      for (const auto& [id, xy] : positions) {
        geometry_msgs::Point pt;
        pt.x = xy.x(), pt.y = xy.y(), pt.z = 0.05;
        nodes.points.push_back(pt);
        std_msgs::ColorRGBA c;
        c.a = 1.0;
        const bool start = id.rfind("start/", 0) == 0;
        c.r = start ? 0.1 : 1.0, c.g = 1.0, c.b = start ? 0.1 : 0.0;
        nodes.colors.push_back(c);
      }
      for (const auto& e : map_->map().edges()) {
        if (e.from.rfind("start/", 0) == 0 && e.to.rfind("start/", 0) == 0) continue;  // the team file's join
        const auto a = positions.find(e.from), b = positions.find(e.to);
        if (a == positions.end() || b == positions.end()) continue;
        for (const auto* p : {&a->second, &b->second}) {
          geometry_msgs::Point pt;
          pt.x = p->x(), pt.y = p->y(), pt.z = 0.05;
          edges.points.push_back(pt);
        }
      }
      ma.markers = {nodes, edges};
      at.header.stamp = g.header.stamp;
      at.robot = agent_;
      at.uid = map_->at();
      changed_ = false;
      if (have_pose && !at.uid.empty()) {
        const Eigen::Vector2d d = map_->displacementSinceRead(now_xy);
        relative.header.stamp = g.header.stamp;
        relative.robot = agent_;
        relative.uid = at.uid;
        relative.displacement.x = d.x();
        relative.displacement.y = d.y();
      }
    }
    if (!relative.uid.empty()) relative_pub_.publish(relative);
    graph_pub_.publish(g);
    marker_pub_.publish(ma);
    if (!at.uid.empty()) position_pub_.publish(at);  // also while it stays: the monitoring agent hears it alive
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& d) {
    std::lock_guard<std::mutex> l(mutex_);
    using diagnostic_msgs::DiagnosticStatus;
    d.summary(bad_detections_ + refused_edges_ > 0 ? DiagnosticStatus::WARN : DiagnosticStatus::OK,
              std::to_string(map_->map().vertices().size()) + " vertices, at " +
                  (map_->at().empty() ? std::string("no tag yet") : map_->at()));
    d.add("vertices", map_->map().vertices().size());
    d.add("measurements", map_->map().measurements().size());
    d.add("measurements merged from teammates", merged_);
    d.add("teammate maps ignored (no radio link)", out_of_range_);
    d.add("teammate edges refused (malformed)", refused_edges_);
    d.add("detections without a pose (dropped)", bad_detections_);
    d.add("teammates placed through a shared tag", placed_);
    d.add("teammate poses on a tag not in this map", unplaced_);
  }

  TopoMapNodeOptions o_;
  std::string agent_, odom_frame_, base_frame_;
  std::unique_ptr<RobotTopoMap> map_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher graph_pub_, position_pub_, marker_pub_, relative_pub_, teammates_pub_;
  ros::Subscriber det_sub_, radio_sub_;
  std::vector<ros::Subscriber> mate_subs_;
  ros::WallTimer timer_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  std::mutex mutex_;
  std::set<std::string> linked_;
  bool have_radio_ = false, started_ = false, changed_ = false;
  long bad_detections_ = 0, refused_edges_ = 0, out_of_range_ = 0, merged_ = 0, placed_ = 0, unplaced_ = 0;
};

}  // namespace rescue_explore

PLUGINLIB_EXPORT_CLASS(rescue_explore::TopoMapNodelet, nodelet::Nodelet)
