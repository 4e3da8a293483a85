// The station of RFID-SLAM (thesis 4.3, SPEC 3.7-3.11): collects every agent's RFID edges ("/<agent>/rfid/edges")
// into the joint graph, optimises it on each new edge, and publishes the corrected graph (rescue_msgs/RfidGraph on
// "rfid_graph", markers with covariance ellipses on "rfid_graph_markers", and the same graph before correction, as
// the agents' odometry placed it, on "rfid_graph_markers_uncorrected"), each agent's corrected trajectory
// (nav_msgs/Path on "<agent>/corrected_path", eq 4.45 over its odometry "/<agent>/odom") and the
// map -> <agent>/odom transforms. An operator's manual alignment of an agent's map ("map_alignment",
// rescue_msgs/MapAlignment: map_from_robot = the agent's start, i.e. where its odometry's origin lies in the map;
// rescue_gui's Align map tool) moves that agent's anchor and re-optimises: tags it shares with others pull against
// the move. With ~database (the command post's mission store, rescue_slam/station_store.h) every accepted edge, each
// alignment, the kept odometry and the last solution are written there, and a restarted station reloads them and
// re-solves before it takes new data; an edge delivered again (a latched topic after a restart) is recognised by
// (agent, tag, time of the read) and skipped, with or without a store. Thin glue around RfidSlamGraph,
// interpolateTrajectory and StationStore.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <set>

#include <Eigen/Eigenvalues>
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/utils.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <rescue_msgs/MapAlignment.h>
#include <rescue_msgs/RfidEdge.h>
#include <rescue_msgs/RfidGraph.h>

#include "rescue_common/ros_conversions.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_common/se2.h"
#include "rescue_common/team.h"
#include "rescue_slam/node_options.h"
#include "rescue_slam/rfid_slam.h"
#include "rescue_slam/rfid_slam_graph.h"
#include "rescue_slam/station_store.h"

namespace rescue_slam {

using rescue_common::composePose;
using rescue_common::interpolatePose;
using rescue_common::inversePose;
using rescue_common::relativePose;
using rescue_common::yawQuaternion;

class RfidSlamStationNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    // Held through the start: no edge may be taken before the stored ones have been replayed.
    std::unique_lock<std::mutex> init_lock(mutex_);
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const RfidSlamStationNodeOptions o = rescue_common::loadParameters(pnh, rfidSlamStationParameters());
    map_frame_ = o.map_frame;
    odom_frame_ = o.odom_frame;
    path_period_ = o.path_period;
    tf_rate_ = o.tf_rate;
    graph_.reset(new RfidSlamGraph(o.graph));
    optimizer_.method =
        o.optimizer == "gn" ? PoseGraphOptimizerOptions::GAUSS_NEWTON : PoseGraphOptimizerOptions::LEVENBERG_MARQUARDT;
    // The team: who is out and where each entered (a rescue_sim scenario file is one). Without it the station
    // cannot anchor anyone's graph: refuse to start.
    if (o.team_file.empty())
      throw std::runtime_error("rfid_slam_station: ~team_file (the agents and their entry poses) is required");
    for (const rescue_common::TeamMember& a : rescue_common::loadTeamFile(o.team_file)) {
      const std::string name = a.name;
      graph_->addAgent(name, a.start, !a.isRobot());
      Track& t = tracks_[name];
      t.start = a.start;
      t.path_pub = nh.advertise<nav_msgs::Path>(name + "/corrected_path", 2, true);
      const std::string heard = o.agent_topic_prefix + "/" + name;
      subs_.push_back(nh.subscribe<rescue_msgs::RfidEdge>(
          heard + "/rfid/edges", o.edge_queue, [this](const rescue_msgs::RfidEdge::ConstPtr& m) { onEdge(m); }));
      subs_.push_back(nh.subscribe<nav_msgs::Odometry>(
          heard + "/odom", 200, [this, name](const nav_msgs::Odometry::ConstPtr& m) { onOdom(name, m); }));
    }
    alignment_sub_ = nh.subscribe("map_alignment", 5, &RfidSlamStationNodelet::onAlignment, this);
    graph_pub_ = nh.advertise<rescue_msgs::RfidGraph>("rfid_graph", 2, true);
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("rfid_graph_markers", 2, true);
    uncorrected_pub_ = nh.advertise<visualization_msgs::MarkerArray>("rfid_graph_markers_uncorrected", 2, true);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID("station");
    diagnostics_->add("rfid slam", this, &RfidSlamStationNodelet::diagnose);
    diag_timer_ =
        nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    if (o.publish_tf)
      tf_timer_ = nh.createTimer(ros::Duration(1.0 / tf_rate_), [this](const ros::TimerEvent&) { publishTf(); });
    path_timer_ = nh.createTimer(ros::Duration(path_period_), [this](const ros::TimerEvent&) { publishPaths(); });
    graph_period_ = o.graph_period;
    settle_after_ = o.settle_after;
    graph_timer_ = nh.createWallTimer(ros::WallDuration(graph_period_), [this](const ros::WallTimerEvent&) {
      std::lock_guard<std::mutex> l(mutex_);
      // The edges have stopped: one full solve, so that the graph depends on the edges alone (not on how a link
      // delayed and batched them), then published.
      if (settle_after_ > 0 && edges_ > 0 && !graph_->fullySolved() &&
          (ros::WallTime::now() - last_edge_).toSec() >= settle_after_) {
        graph_->requireFullSolve();
        ++settle_solves_;
        reoptimize(graph_stamp_);
      }
      if (graph_stale_ && graphDue()) publishGraph(graph_stamp_);
    });
    if (!o.database.empty()) openStore(o.database);
    store_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
      std::lock_guard<std::mutex> l(mutex_);
      std::string error;
      if (store_.isOpen() && !store_.flushOdometry(&error)) storeError("odometry", error);
    });
    NODELET_INFO("rfid_slam_station: %zu agents", tracks_.size());
  }

 private:
  struct Track {
    Eigen::Vector3d start = Eigen::Vector3d::Zero();
    std::vector<double> t;
    std::vector<Eigen::Vector3d> odom;            // agent's odometry poses in its odom frame
    std::vector<std::pair<double, int>> anchors;  // (time of the read, graph vertex)
    Eigen::Vector3d map_to_odom = Eigen::Vector3d::Zero();
    bool have_correction = false;
    bool path_stale = true;  // odometry or corrections changed since the path was last published
    ros::Publisher path_pub;
  };

  void onOdom(const std::string& agent, const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    Track& tr = tracks_[agent];
    const double t = m->header.stamp.toSec();
    const double yaw = tf2::getYaw(m->pose.pose.orientation);
    if (!std::isfinite(m->pose.pose.position.x) || !std::isfinite(yaw) || (!tr.t.empty() && t <= tr.t.back())) return;
    // Keep a pose every 5 cm or 0.1 s: enough for the path, bounded memory on long missions.
    const Eigen::Vector3d p(m->pose.pose.position.x, m->pose.pose.position.y, yaw);
    if (!tr.t.empty() && t - tr.t.back() < 0.1 && (p - tr.odom.back()).head<2>().norm() < 0.05) return;
    tr.t.push_back(t);
    tr.odom.push_back(p);
    tr.path_stale = true;
    if (store_.isOpen()) store_.queueOdometry(agent, t, p);
  }

  // The mission store: opened, and what it holds replayed into the graph (edges in their order, each agent's last
  // alignment, its odometry), then one full solve. Under mutex_ (onInit). A store that cannot be opened is reported
  // and the station runs from memory.
  void openStore(const std::string& path) {
    std::string error;
    if (!store_.open(path, &error)) {
      NODELET_ERROR("rfid_slam_station: mission store not opened (%s); running from memory only", error.c_str());
      store_error_ = error;
      ++store_errors_;
      return;
    }
    store_path_ = path;
    StationSnapshot snap;
    if (!store_.load(&snap, &error)) {
      storeError("load", error);
      return;
    }
    for (const auto& kv : snap.odometry) {
      auto it = tracks_.find(kv.first);
      if (it == tracks_.end()) continue;
      for (const auto& o : kv.second) {
        it->second.t.push_back(o.first);
        it->second.odom.push_back(o.second);
      }
    }
    for (const StoredEdge& e : snap.edges) {
      if (!graph_->hasAgent(e.agent)) continue;
      const int v = graph_->addEdge(e.agent, e.to_uid, e.t_to, e.displacement, e.covariance);
      if (v < 0) continue;
      seen_edges_.insert(edgeKey(e.agent, e.to_uid, e.t_to));
      tracks_[e.agent].anchors.emplace_back(e.t_to, v);
      ++edges_;
      ++restored_edges_;
    }
    for (const auto& kv : snap.starts) {
      if (!graph_->setStart(kv.first, kv.second)) continue;
      tracks_[kv.first].start = kv.second;
    }
    if (restored_edges_ > 0) reoptimize(ros::Time::now());
    NODELET_INFO("rfid_slam_station: mission store %s: %lu edges, %zu alignments, odometry of %zu agents restored%s",
                 path.c_str(), restored_edges_, snap.starts.size(), snap.odometry.size(),
                 snap.have_solution
                     ? (", chi2 " + std::to_string(last_chi2_) + " (stored: " + std::to_string(snap.chi2) + ")").c_str()
                     : "");
  }

  static std::string edgeKey(const std::string& agent, const std::string& uid, double t) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "|%.6f", t);
    return agent + "|" + uid + buf;
  }

  void storeError(const char* what, const std::string& error) {
    ++store_errors_;
    store_error_ = std::string(what) + ": " + error;
    NODELET_ERROR_THROTTLE(5.0, "rfid_slam_station: mission store %s", store_error_.c_str());
  }

  void onEdge(const rescue_msgs::RfidEdge::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!graph_->hasAgent(m->agent)) {
      ++rejected_;
      NODELET_WARN_THROTTLE(5.0, "rfid_slam_station: edge from unknown agent '%s' dropped", m->agent.c_str());
      return;
    }
    Eigen::Matrix3d cov = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m->covariance.data());
    const Eigen::Vector3d d(m->displacement.x, m->displacement.y, m->displacement.theta);
    const std::string key = edgeKey(m->agent, m->to_uid, m->t_to.toSec());
    if (seen_edges_.count(key)) {
      ++duplicate_edges_;  // delivered again (a latched topic after a restart): in the graph already
      return;
    }
    if (!d.allFinite() || !cov.allFinite()) {
      ++rejected_;
      NODELET_WARN_THROTTLE(5.0, "rfid_slam_station: non-finite edge %s -> %s from %s dropped", m->from_uid.c_str(),
                            m->to_uid.c_str(), m->agent.c_str());
      return;
    }
    if (store_.isOpen()) {
      StoredEdge e;
      e.agent = m->agent, e.from_uid = m->from_uid, e.to_uid = m->to_uid, e.counter = m->counter;
      e.t_from = m->t_from.toSec(), e.t_to = m->t_to.toSec(), e.displacement = d, e.covariance = cov;
      e.kind = m->kind;
      std::string error;
      const int stored = store_.addEdge(e, &error);
      if (stored == 0) {
        seen_edges_.insert(key);
        ++duplicate_edges_;
        return;
      }
      if (stored < 0) storeError("edge", error);  // kept in memory all the same
    }
    const int v = graph_->addEdge(m->agent, m->to_uid, m->t_to.toSec(), d, cov);
    if (v < 0) {
      ++rejected_;
      NODELET_WARN_THROTTLE(5.0, "rfid_slam_station: non-finite edge %s -> %s from %s dropped", m->from_uid.c_str(),
                            m->to_uid.c_str(), m->agent.c_str());
      return;
    }
    seen_edges_.insert(key);
    tracks_[m->agent].anchors.emplace_back(m->t_to.toSec(), v);
    ++edges_;
    last_edge_ = ros::WallTime::now();
    reoptimize(m->t_to);
  }

  // Optimises the graph and publishes what follows from it: corrections, graph, paths. Under mutex_.
  void reoptimize(const ros::Time& stamp) {
    const ros::WallTime t0 = ros::WallTime::now();
    const auto r = graph_->optimize(optimizer_);
    last_solve_s_ = (ros::WallTime::now() - t0).toSec();
    if (!r.error.empty()) NODELET_ERROR_THROTTLE(5.0, "rfid_slam_station: graph not optimised: %s", r.error.c_str());
    last_chi2_ = r.final_chi2;
    if (store_.isOpen()) {
      std::vector<StoredVertex> vs;
      for (const RfidVertex& rv : graph_->vertices()) {
        StoredVertex sv;
        sv.uid = rv.uid, sv.agent = rv.agent, sv.t = rv.t, sv.pose = graph_->pose(rv.id);
        vs.push_back(sv);
      }
      std::string error;
      if (!store_.saveSolution(last_chi2_, vs, stamp.toSec(), &error)) storeError("solution", error);
    }
    updateCorrections();
    graph_stamp_ = stamp;
    if (graphDue())
      publishGraph(stamp);
    else
      graph_stale_ = true;                                 // the graph timer publishes it
    for (auto& kv : tracks_) kv.second.path_stale = true;  // every corrected read may have moved
    publishPathsLocked();
  }

  void onAlignment(const rescue_msgs::MapAlignment::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    const Eigen::Vector3d start(m->map_from_robot.x, m->map_from_robot.y, m->map_from_robot.theta);
    if (!graph_->hasAgent(m->robot) || !start.allFinite()) {
      ++alignments_refused_;
      NODELET_WARN("rfid_slam_station: alignment of '%s' refused: %s", m->robot.c_str(),
                   graph_->hasAgent(m->robot) ? "not finite" : "no such agent");
      return;
    }
    graph_->setStart(m->robot, start);
    std::string error;
    if (store_.isOpen() && !store_.addAlignment(m->robot, start, ros::Time::now().toSec(), &error))
      storeError("alignment", error);
    Track& tr = tracks_[m->robot];
    tr.start = start;
    ++alignments_;
    NODELET_INFO("rfid_slam_station: %s's map aligned by the operator: start (%.2f, %.2f, %.2f)", m->robot.c_str(),
                 start.x(), start.y(), start.z());
    reoptimize(ros::Time::now());
  }

  // Odometry pose of an agent at time t, interpolated between its kept samples (kept every 5 cm or 0.1 s, so the
  // nearest one can be a few cm from the pose at a read), and the index of the nearest sample; false if no sample
  // lies within 0.5 s.
  bool odomAt(const Track& tr, double t, Eigen::Vector3d* pose, size_t* index) const {
    if (tr.t.empty()) return false;
    const size_t k = std::lower_bound(tr.t.begin(), tr.t.end(), t) - tr.t.begin();
    size_t best = std::min(k, tr.t.size() - 1);
    if (k > 0 && (k == tr.t.size() || std::abs(tr.t[k - 1] - t) < std::abs(tr.t[best] - t))) best = k - 1;
    if (std::abs(tr.t[best] - t) > 0.5) return false;
    *index = best;
    if (k == 0 || k == tr.t.size())
      *pose = tr.odom[best];
    else
      *pose = interpolatePose(tr.odom[k - 1], tr.odom[k], (t - tr.t[k - 1]) / (tr.t[k] - tr.t[k - 1]));
    return true;
  }

  void updateCorrections() {
    for (auto& kv : tracks_) {
      Track& tr = kv.second;
      if (tr.anchors.empty()) continue;
      size_t k;
      Eigen::Vector3d at_read;
      if (!odomAt(tr, tr.anchors.back().first, &at_read, &k)) continue;
      // map -> odom: the corrected pose of the last read, composed with the inverse of the odometry pose at it.
      tr.map_to_odom = composePose(graph_->pose(tr.anchors.back().second), inversePose(at_read));
      tr.have_correction = true;
    }
  }

  void publishTf() {
    std::lock_guard<std::mutex> l(mutex_);
    const ros::Time now = ros::Time::now();
    for (const auto& kv : tracks_) {
      const Eigen::Vector3d& c = kv.second.have_correction ? kv.second.map_to_odom : kv.second.start;
      geometry_msgs::TransformStamped t;
      t.header.stamp = now;
      t.header.frame_id = map_frame_;
      t.child_frame_id = kv.first + "/" + odom_frame_;
      t.transform.translation.x = c.x();
      t.transform.translation.y = c.y();
      t.transform.rotation = yawQuaternion(c.z());
      tf_.sendTransform(t);
    }
  }

  void publishPaths() {
    std::lock_guard<std::mutex> l(mutex_);
    publishPathsLocked();
  }

  void publishPathsLocked() {
    for (auto& kv : tracks_) {
      Track& tr = kv.second;
      // The timer only republishes what changed: interpolating a long track again for nothing costs O(track).
      if (tr.odom.empty() || !tr.path_stale) continue;
      tr.path_stale = false;
      std::vector<Eigen::Vector3d> x;
      x.reserve(tr.odom.size());
      for (const auto& p : tr.odom) x.push_back(composePose(tr.start, p));
      std::vector<TrajectoryAnchor> anchors;
      for (const auto& a : tr.anchors) {
        size_t k;
        Eigen::Vector3d at_read;
        // The corrected pose at the read, carried by odometry to the nearest kept sample.
        if (odomAt(tr, a.first, &at_read, &k))
          anchors.push_back(
              TrajectoryAnchor{k, composePose(graph_->pose(a.second), relativePose(at_read, tr.odom[k]))});
      }
      const auto y = interpolateTrajectory(x, anchors, InterpolationWeight::ARC_LENGTH);
      nav_msgs::PathPtr path(new nav_msgs::Path);
      path->header.stamp = ros::Time(tr.t.back());
      path->header.frame_id = map_frame_;
      for (size_t i = 0; i < y.size(); ++i) {
        geometry_msgs::PoseStamped ps;
        ps.header.stamp = ros::Time(tr.t[i]);
        ps.header.frame_id = map_frame_;
        ps.pose.position.x = y[i].x();
        ps.pose.position.y = y[i].y();
        ps.pose.orientation = yawQuaternion(y[i].z());
        path->poses.push_back(ps);
      }
      tr.path_pub.publish(path);
    }
  }

  // An edge from a to b (x, y of each) on a LINE_LIST marker.
  static void pushSegment(visualization_msgs::Marker* lines, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    geometry_msgs::Point pa, pb;
    pa.x = a.x(), pa.y = a.y(), pb.x = b.x(), pb.y = b.y();
    lines->points.push_back(pa);
    lines->points.push_back(pb);
  }

  // A graph publication is due graph_period after the last, and never before four times its own cost has passed
  // (its marginal covariances grow as n^2: on a large graph the edges that keep coming get at least 80 % of the time),
  // unless no edge has come for graph_period: then nothing waits behind it, and the last state goes out now.
  bool graphDue() const {
    const ros::WallTime now = ros::WallTime::now();
    const double since_publication = (now - last_graph_pub_).toSec();
    const bool idle = (now - last_edge_).toSec() >= graph_period_;
    return since_publication >= std::max(graph_period_, 4.0 * last_graph_cost_) ||
           (idle && since_publication >= graph_period_);
  }

  void publishGraph(const ros::Time& stamp) {
    graph_stale_ = false;
    const ros::WallTime started = ros::WallTime::now();
    const auto marg = graph_->marginalCovariances();
    rescue_msgs::RfidGraphPtr g(new rescue_msgs::RfidGraph);
    g->header.stamp = stamp;
    g->header.frame_id = map_frame_;
    g->corrected = true;
    g->chi2 = last_chi2_;
    visualization_msgs::MarkerArray ma;
    visualization_msgs::Marker clear;
    clear.action = visualization_msgs::Marker::DELETEALL;
    ma.markers.push_back(clear);
    visualization_msgs::Marker lines;
    lines.header = g->header;
    lines.ns = "rfid_edges";
    lines.type = visualization_msgs::Marker::LINE_LIST;
    lines.scale.x = 0.03;
    lines.color.r = 0.0, lines.color.g = 0.7, lines.color.b = 0.9, lines.color.a = 0.8;
    lines.pose.orientation.w = 1.0;
    for (const auto& v : graph_->vertices()) {
      rescue_msgs::RfidNode n;
      n.uid = v.uid;
      n.type = v.start ? rescue_msgs::RfidNode::START : rescue_msgs::RfidNode::RFID;
      const Eigen::Vector3d p = graph_->pose(v.id);
      n.pose.x = p.x(), n.pose.y = p.y(), n.pose.theta = p.z();
      const Eigen::Matrix3d c = marg.count(v.id) ? marg.at(v.id) : Eigen::Matrix3d::Zero();
      for (int i = 0; i < 9; ++i) n.covariance[i] = c(i / 3, i % 3);
      g->nodes.push_back(n);
      // 2-sigma position ellipse: a flat cylinder scaled and turned along the covariance's eigenvectors.
      visualization_msgs::Marker e;
      e.header = g->header;
      e.ns = "rfid_covariance";
      e.id = v.id;
      e.type = visualization_msgs::Marker::CYLINDER;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(c.topLeftCorner<2, 2>());
      const Eigen::Vector2d ev = es.eigenvalues().cwiseMax(1e-6);
      const Eigen::Vector2d ax = es.eigenvectors().col(1);
      e.pose.position.x = p.x(), e.pose.position.y = p.y(), e.pose.position.z = 0.02;
      e.pose.orientation = yawQuaternion(std::atan2(ax.y(), ax.x()));
      // Clamped at 4 m across: a vertex known only through a long dead-reckoned chain would cover the whole map.
      e.scale.x = std::min(4.0, std::max(0.05, 4.0 * std::sqrt(ev(1))));
      e.scale.y = std::min(4.0, std::max(0.05, 4.0 * std::sqrt(ev(0))));
      e.scale.z = 0.01;
      e.color.r = v.start ? 0.2 : 1.0, e.color.g = v.start ? 1.0 : 0.6, e.color.b = 0.1, e.color.a = 0.35;
      ma.markers.push_back(e);
    }
    for (const auto& ed : graph_->graph().edges) {
      pushSegment(&lines, graph_->pose(ed.from), graph_->pose(ed.to));
      rescue_msgs::RfidEdge m;
      m.agent = graph_->vertices()[ed.to].agent;
      m.from_uid = graph_->vertices()[ed.from].uid;
      m.to_uid = graph_->vertices()[ed.to].uid;
      m.displacement.x = ed.measurement.x(), m.displacement.y = ed.measurement.y(),
      m.displacement.theta = ed.measurement.z();
      const Eigen::Matrix3d cov = ed.information.inverse();
      for (int i = 0; i < 9; ++i) m.covariance[i] = cov(i / 3, i % 3);
      m.kind = m.from_uid == m.to_uid ? rescue_msgs::RfidEdge::LOOP : rescue_msgs::RfidEdge::ODOMETRY;
      g->edges.push_back(m);
    }
    ma.markers.push_back(lines);
    graph_pub_.publish(g);
    marker_pub_.publish(ma);
    // Before correction: every vertex where its agent's odometry put it (dead reckoning from its start), grey.
    visualization_msgs::MarkerArray before;
    before.markers.push_back(clear);
    visualization_msgs::Marker edges = lines, points;
    edges.ns = "rfid_edges_uncorrected";
    edges.points.clear();
    edges.color.r = edges.color.g = edges.color.b = 0.6f, edges.color.a = 0.7f;
    points = edges;
    points.ns = "rfid_vertices_uncorrected";
    points.type = visualization_msgs::Marker::SPHERE_LIST;
    points.scale.x = points.scale.y = points.scale.z = 0.15;
    for (const auto& v : graph_->vertices()) {
      const Eigen::Vector3d p = graph_->deadReckonedPose(v.id);
      geometry_msgs::Point q;
      q.x = p.x(), q.y = p.y(), q.z = 0.02;
      points.points.push_back(q);
    }
    for (const auto& ed : graph_->graph().edges)
      pushSegment(&edges, graph_->deadReckonedPose(ed.from), graph_->deadReckonedPose(ed.to));
    before.markers.push_back(points);
    before.markers.push_back(edges);
    uncorrected_pub_.publish(before);
    last_graph_pub_ = ros::WallTime::now();
    last_graph_cost_ = (last_graph_pub_ - started).toSec();
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> l(mutex_);
    if (tracks_.empty())
      s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no agents configured");
    else if (edges_ == 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no RFID edge yet");
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "optimising");
    s.add("agents", tracks_.size());
    s.add("edges", edges_);
    s.add("loop edges", graph_ ? graph_->loopEdges() : 0);
    s.add("vertices", graph_ ? graph_->vertices().size() : 0);
    s.add("last chi2", last_chi2_);
    s.add("last solve (s)", last_solve_s_);
    s.add("last graph publication (s)", last_graph_cost_);
    s.add("full solves once the edges stopped", settle_solves_);
    s.add("rejected edges", rejected_);
    s.add("manual alignments", alignments_);
    s.add("manual alignments refused", alignments_refused_);
    s.add("edges delivered again (skipped)", duplicate_edges_);
    s.add("mission store", store_.isOpen() ? store_path_ : std::string("none (memory only)"));
    s.add("edges restored from the store", restored_edges_);
    s.add("store errors", store_errors_);
    if (store_errors_ > 0) {
      s.mergeSummary(diagnostic_msgs::DiagnosticStatus::WARN, "mission store: " + store_error_);
    }
  }

  std::unique_ptr<RfidSlamGraph> graph_;
  PoseGraphOptimizerOptions optimizer_;
  std::map<std::string, Track> tracks_;
  std::string map_frame_ = "map", odom_frame_ = "odom";
  double path_period_ = 2.0;   // s between corrected-path updates without new edges
  double tf_rate_ = 10.0;      // Hz of map -> <agent>/odom
  double graph_period_ = 0.5;  // s (wall) between graph publications at most
  bool graph_stale_ = false;   // solved since the last graph publication
  ros::Time graph_stamp_;
  ros::WallTime last_graph_pub_;
  ros::WallTime last_edge_;  // when the last edge was solved in
  double settle_after_ = 2.0;
  long settle_solves_ = 0;
  double last_graph_cost_ = 0.0;  // s (wall) the last graph publication took
  ros::WallTimer graph_timer_;
  double last_chi2_ = 0.0, last_solve_s_ = 0.0;
  unsigned long edges_ = 0, rejected_ = 0, alignments_ = 0, alignments_refused_ = 0;
  unsigned long duplicate_edges_ = 0, restored_edges_ = 0, store_errors_ = 0;
  StationStore store_;
  std::string store_path_, store_error_;
  std::set<std::string> seen_edges_;  // (agent, tag, time of the read) of every edge in the graph
  ros::Subscriber alignment_sub_;
  std::mutex mutex_;
  std::vector<ros::Subscriber> subs_;
  ros::Publisher graph_pub_, marker_pub_, uncorrected_pub_;
  tf2_ros::TransformBroadcaster tf_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer diag_timer_, store_timer_;
  ros::Timer tf_timer_, path_timer_;
};

}  // namespace rescue_slam

PLUGINLIB_EXPORT_CLASS(rescue_slam::RfidSlamStationNodelet, nodelet::Nodelet)
