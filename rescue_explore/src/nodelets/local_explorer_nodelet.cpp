// A robot explores by itself (thesis 6.2; rescue_explore/local_explorer.h): "local_costmap" (rescue_mapping's
// planning grid, odom frame) and the robot's pose (tf odom -> base_link) in, "cmd_vel" out. It writes its visited
// poses into the pose-memory section of the tags it reads ("rfid/detections"; rfid/read, rfid/write) and releases
// tags by the deployment policy (deploy_tag), checking that each released tag is read back. Out for rviz:
// "explore/path" (nav_msgs/Path), "explore/target" (rescue_msgs/ExplorationTarget), "explore/markers" (frontiers,
// target, tags with their memory, trail). Service calls run on a worker thread: the control loop never waits.
// The operator (IncidentCommander, rescue_msgs/HighLevelCommand on "high_level_command"): STOP holds the robot until
// BEHAVIOR "explore"; GOTO_POSE drives to a point (any frame tf knows, e.g. map) and then explores on; BEHAVIOR
// "go_home" drives to the entry (odom origin). Commands on the drive topic from another node (RoboGui, a joypad)
// take precedence: the explorer stays off it for operator_yield_time after each.
#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include <actionlib/server/simple_action_server.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <rescue_msgs/DeployTag.h>
#include <rescue_msgs/HighLevelCommand.h>
#include <rescue_msgs/ExplorationTarget.h>
#include <rescue_msgs/FrontierTags.h>
#include <rescue_msgs/LurkerCommand.h>
#include <rescue_msgs/GotoRfidAction.h>
#include <rescue_msgs/RfidGraph.h>
#include <rescue_msgs/TeammatePose.h>
#include <rescue_msgs/ReadTag.h>
#include <rescue_msgs/RfidDetection.h>
#include <rescue_msgs/WriteTag.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_common/tag_layout.h"
#include "rescue_common/team.h"
#include "rescue_explore/local_explorer.h"
#include "rescue_explore/node_options.h"

namespace rescue_explore {

class LocalExplorerNodelet : public nodelet::Nodelet {
 public:
  ~LocalExplorerNodelet() override {
    {
      std::lock_guard<std::mutex> l(jobs_mutex_);
      stopping_ = true;
    }
    jobs_cv_.notify_all();
    if (worker_.joinable()) worker_.join();
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    o_ = rescue_common::loadParameters(pnh, localExplorerParameters());
    prefix_ = rescue_common::tfPrefix(pnh, nh.getNamespace());
    agent_ = prefix_.empty() ? std::string("robot") : prefix_;
    odom_frame_ = rescue_common::prefixedFrame(prefix_, o_.odom_frame);
    base_frame_ = rescue_common::prefixedFrame(prefix_, o_.base_frame);
    LocalExplorerOptions eo = o_.explorer;
    if (!o_.team_file.empty()) {
      const auto team = rescue_common::loadTeamFile(o_.team_file);  // a TeamFileError stops the nodelet, with why
      const auto* me = rescue_common::findMember(team, agent_);
      if (!me) throw std::runtime_error("local_explorer: " + agent_ + " is not in the team file " + o_.team_file);
      eo.odom_heading = me->start.z();
    }
    explorer_.reset(new LocalExplorer(eo));
    tf_buffer_.reset(new tf2_ros::Buffer);
    tf_listener_.reset(new tf2_ros::TransformListener(*tf_buffer_));
    if (o_.drive == "lurker_cmd") {
      cmd_pub_ = nh.advertise<rescue_msgs::LurkerCommand>("lurker_cmd", 5);
      operator_sub_ = nh.subscribe("lurker_cmd", 10, &LocalExplorerNodelet::onDriveLurker, this);
    } else {
      cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 5);
      operator_sub_ = nh.subscribe("cmd_vel", 10, &LocalExplorerNodelet::onDriveTwist, this);
    }
    high_level_sub_ = nh.subscribe("high_level_command", 5, &LocalExplorerNodelet::onHighLevel, this);
    path_pub_ = nh.advertise<nav_msgs::Path>("explore/path", 2);
    target_pub_ = nh.advertise<rescue_msgs::ExplorationTarget>("explore/target", 2);
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("explore/markers", 2);
    grid_sub_ = nh.subscribe("local_costmap", 2, &LocalExplorerNodelet::onGrid, this);
    det_sub_ = nh.subscribe("rfid/detections", 50, &LocalExplorerNodelet::onDetection, this);
    topo_sub_ = nh.subscribe("topo_graph", 2, &LocalExplorerNodelet::onTopoGraph, this);
    mates_sub_ =
        nh.subscribe<rescue_msgs::TeammatePose>("teammates", 20, [this](const rescue_msgs::TeammatePose::ConstPtr& m) {
          std::lock_guard<std::mutex> l(mutex_);
          const Eigen::Vector2d xy(m->pose_in_my_frame.x, m->pose_in_my_frame.y);
          if (m->header.frame_id != odom_frame_ || !xy.allFinite() || m->robot == agent_) {
            ++bad_teammates_;
            return;
          }
          teammates_[m->robot] = {xy, ros::Time::now()};
        });
    frontier_pub_ = nh.advertise<rescue_msgs::FrontierTags>("explore/frontier_tags", 5);
    goto_.reset(new GotoServer(nh, "explore/goto_rfid", false));
    goto_->registerGoalCallback([this] { onGotoGoal(); });
    goto_->registerPreemptCallback([this] {
      std::lock_guard<std::mutex> l(mutex_);
      endGoto(std::nullopt, "cancelled");
    });
    goto_->start();
    read_ = nh.serviceClient<rescue_msgs::ReadTag>("rfid/read");
    write_ = nh.serviceClient<rescue_msgs::WriteTag>("rfid/write");
    deploy_ = nh.serviceClient<rescue_msgs::DeployTag>("deploy_tag");
    worker_ = std::thread([this] { work(); });
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(agent_);
    diagnostics_->add("local explorer", this, &LocalExplorerNodelet::diagnose);
    control_timer_ = nh.createTimer(ros::Duration(o_.control_period), [this](const ros::TimerEvent&) { control(); });
    // The MCU's watchdog counts wall time; a simulator that waits for its slowest consumer stops the ROS clock, and
    // with it the control loop. While the clock stands still the last command is still current: repeat it. Once the
    // clock moves on, only a new control step sends commands (a stuck loop lets the watchdog stop the motors).
    keepalive_timer_ = nh.createWallTimer(ros::WallDuration(o_.control_period), [this](const ros::WallTimerEvent&) {
      std::lock_guard<std::mutex> l(cmd_mutex_);
      if (!have_cmd_ || (ros::Time::now() - last_cmd_stamp_).toSec() >= o_.control_period) return;
      if ((ros::WallTime::now() - last_cmd_wall_).toSec() < o_.control_period) return;
      send(last_cmd_);
      last_cmd_wall_ = ros::WallTime::now();
    });
    report_timer_ = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent&) { reportFrontierTags(); });
    marker_timer_ = nh.createWallTimer(ros::WallDuration(o_.marker_period), [this](const ros::WallTimerEvent&) {
      publishMarkers();
      diagnostics_->update();
    });
    NODELET_INFO("local_explorer: %s explores on %s (odom heading %.2f rad in the map)", agent_.c_str(),
                 grid_sub_.getTopic().c_str(), eo.odom_heading);
  }

 private:
  void onGrid(const nav_msgs::OccupancyGrid::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    if (m->header.frame_id != odom_frame_) {
      ++bad_grids_;
      NODELET_WARN_THROTTLE(10.0, "local_explorer: a grid in frame %s, not %s; dropped", m->header.frame_id.c_str(),
                            odom_frame_.c_str());
      return;
    }
    PlanningGrid g;
    g.width = static_cast<int>(m->info.width);
    g.height = static_cast<int>(m->info.height);
    g.resolution = m->info.resolution;
    g.origin = Eigen::Vector2d(m->info.origin.position.x, m->info.origin.position.y);
    g.values.assign(m->data.begin(), m->data.end());
    if (!g.valid() || !g.origin.allFinite() || std::fabs(tf2::getYaw(m->info.origin.orientation)) > 1e-6) {
      ++bad_grids_;
      NODELET_WARN_THROTTLE(10.0, "local_explorer: a malformed grid (%ux%u at %.3f m, data %zu); dropped",
                            m->info.width, m->info.height, m->info.resolution, m->data.size());
      return;
    }
    explorer_->setGrid(g);
    ++grids_;
  }

  // The drive command: a Twist for the Zerg's MCU, track relays for the Lurker's.
  void send(const geometry_msgs::Twist& cmd) {
    if (o_.drive != "lurker_cmd") {
      cmd_pub_.publish(cmd);
      return;
    }
    FollowCommand c;
    c.v = cmd.linear.x;
    c.omega = cmd.angular.z;
    const TrackCommand t = trackCommandFor(c, o_.spin_rate);
    rescue_msgs::LurkerCommand m;
    m.header.stamp = ros::Time::now();
    m.left_track = static_cast<int8_t>(t.left);
    m.right_track = static_cast<int8_t>(t.right);
    cmd_pub_.publish(m);
  }

  // Tag positions (this robot's odom frame) from its topological map, for GotoRfid.
  void onTopoGraph(const rescue_msgs::RfidGraph::ConstPtr& g) {
    std::lock_guard<std::mutex> l(mutex_);
    if (g->header.frame_id != odom_frame_) {
      ++bad_graphs_;
      return;
    }
    for (const auto& n : g->nodes)
      if (std::isfinite(n.pose.x) && std::isfinite(n.pose.y))
        tag_positions_[n.uid] = Eigen::Vector2d(n.pose.x, n.pose.y);
  }

  // A command on the drive topic: from another node (the operator), the explorer yields; its own are ignored.
  void onDrive(const std::string& publisher) {
    if (publisher == ros::this_node::getName()) return;
    std::lock_guard<std::mutex> l(cmd_mutex_);
    last_operator_cmd_ = ros::WallTime::now();
    have_cmd_ = false;  // the keep-alive must not repeat the explorer's last command over the operator's
  }
  void onDriveTwist(const ros::MessageEvent<geometry_msgs::Twist const>& e) { onDrive(e.getPublisherName()); }
  void onDriveLurker(const ros::MessageEvent<rescue_msgs::LurkerCommand const>& e) { onDrive(e.getPublisherName()); }

  void onHighLevel(const rescue_msgs::HighLevelCommandConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    ++operator_commands_;
    if (!m->robot.empty() && m->robot != agent_) {
      last_operator_note_ = "command for " + m->robot + " ignored";
      return;
    }
    auto driveTo = [this](const Eigen::Vector2d& goal, const std::string& what) {
      if (goto_goal_) endGoto(std::nullopt, "replaced by the operator's " + what);
      halted_ = false;
      explorer_->setGlobalGoal(goal);
      goto_goal_ = goal;
      goto_uid_ = what;
      goto_no_path_since_ = -1.0;
      last_operator_note_ = what + " at (" + std::to_string(goal.x()) + ", " + std::to_string(goal.y()) + ") in odom";
      NODELET_INFO("local_explorer: operator: %s", last_operator_note_.c_str());
    };
    if (m->type == rescue_msgs::HighLevelCommand::STOP) {
      if (goto_goal_) endGoto(std::nullopt, "stopped by the operator");
      halted_ = true;
      last_operator_note_ = "stopped";
      NODELET_INFO("local_explorer: operator: stop");
    } else if (m->type == rescue_msgs::HighLevelCommand::GOTO_POSE) {
      geometry_msgs::PointStamped in, out;
      in.header = m->target.header;
      in.header.stamp = ros::Time(0);  // the latest correction: a target is a place, not a moment
      in.point = m->target.pose.position;
      try {
        out = tf_buffer_->transform(in, odom_frame_, ros::Duration(0.2));
      } catch (const tf2::TransformException& e) {
        ++operator_rejected_;
        last_operator_note_ = std::string("target refused: no transform to ") + odom_frame_ + ": " + e.what();
        NODELET_WARN("local_explorer: %s", last_operator_note_.c_str());
        return;
      }
      if (!std::isfinite(out.point.x) || !std::isfinite(out.point.y)) {
        ++operator_rejected_;
        last_operator_note_ = "target refused: not finite";
        return;
      }
      driveTo(Eigen::Vector2d(out.point.x, out.point.y), "operator target");
    } else if (m->type == rescue_msgs::HighLevelCommand::BEHAVIOR && m->behavior == "explore") {
      if (goto_goal_) endGoto(std::nullopt, "back to exploration by the operator");
      halted_ = false;
      last_operator_note_ = "exploring";
    } else if (m->type == rescue_msgs::HighLevelCommand::BEHAVIOR && m->behavior == "go_home") {
      driveTo(Eigen::Vector2d::Zero(), "home");
    } else {
      ++operator_rejected_;
      last_operator_note_ =
          "behaviour '" + m->behavior + "' (type " + std::to_string(m->type) + ") is not one the local explorer runs";
      NODELET_WARN("local_explorer: %s", last_operator_note_.c_str());
    }
  }

  void onGotoGoal() {
    const auto goal = goto_->acceptNewGoal();
    std::lock_guard<std::mutex> l(mutex_);
    if (!goal || goal->uid.empty()) {
      endGoto(false, "a GotoRfid goal needs a tag uid");
      return;
    }
    std::optional<Eigen::Vector2d> at;
    if (const auto it = explorer_->lrs().find(goal->uid); it != explorer_->lrs().end()) at = it->second.position;
    if (!at)
      if (const auto it = tag_positions_.find(goal->uid); it != tag_positions_.end()) at = it->second;
    goto_uid_ = goal->uid;
    if (!at) {
      endGoto(false, "tag " + goal->uid + " is not in the topological map");
      return;
    }
    explorer_->setGlobalGoal(*at);
    goto_goal_ = *at;
    goto_no_path_since_ = -1.0;
    ++goto_received_;
    NODELET_INFO("local_explorer: global task: tag %s at (%.2f, %.2f)", goal->uid.c_str(), at->x(), at->y());
  }

  // Ends the current GotoRfid step: accomplished (true), failed (false) or cancelled (nothing). Under mutex_.
  void endGoto(std::optional<bool> accomplished, const std::string& reason) {
    rescue_msgs::GotoRfidResult r;
    r.reason = reason;
    if (accomplished && *accomplished) {
      r.status = rescue_msgs::GotoRfidResult::ACCOMPLISHED;
      if (goto_->isActive()) goto_->setSucceeded(r, reason);
      ++goto_accomplished_;
    } else if (accomplished) {
      r.status = rescue_msgs::GotoRfidResult::FAILURE;
      if (goto_->isActive()) goto_->setAborted(r, reason);
      ++goto_failed_;
      NODELET_WARN("local_explorer: global task %s failed: %s", goto_uid_.c_str(), reason.c_str());
    } else {
      r.status = rescue_msgs::GotoRfidResult::FAILURE;
      if (goto_->isActive()) goto_->setPreempted(r, reason);
    }
    goto_goal_.reset();
    explorer_->setGlobalGoal(std::nullopt);  // back to local exploration until the next step arrives
  }

  // Under mutex_, once per control step.
  void checkGoto(double t, const Eigen::Vector3d& p) {
    if (!goto_goal_) return;
    if (explorer_->globalGoalReached()) {
      endGoto(true, "at tag " + goto_uid_);
      return;
    }
    if (!explorer_->status().path.empty()) {
      goto_no_path_since_ = -1.0;
    } else if (goto_no_path_since_ < 0.0) {
      goto_no_path_since_ = t;
    } else if (t - goto_no_path_since_ > o_.goto_fail_time) {
      endGoto(false, "no path to tag " + goto_uid_ + ": " + explorer_->status().note);
      return;
    }
    rescue_msgs::GotoRfidFeedback f;
    f.distance = static_cast<float>((*goto_goal_ - p.head<2>()).norm());
    goto_->publishFeedback(f);
  }

  void reportFrontierTags() {
    rescue_msgs::FrontierTags f;
    {
      std::lock_guard<std::mutex> l(mutex_);
      const auto mode = explorer_->status().mode;
      if (mode == ExplorerStatus::WAITING) return;
      f.exhausted = mode == ExplorerStatus::RETURNING || mode == ExplorerStatus::DONE;
      for (const auto& [uid, tag] : explorer_->lrs()) {
        if ((tag.position - last_pose_.head<2>()).norm() > o_.frontier_report_distance) continue;
        const auto b =
            f.exhausted ? std::optional<bool>(false) : explorer_->tagBordersFrontier(uid, o_.frontier_radius);
        if (!b) continue;
        f.uids.push_back(uid);
        f.frontier.push_back(*b);
      }
    }
    f.header.stamp = ros::Time::now();
    f.robot = agent_;
    frontier_pub_.publish(f);
  }

  bool pose(Eigen::Vector3d* p, ros::Time* stamp) {
    try {
      const auto t = tf_buffer_->lookupTransform(odom_frame_, base_frame_, ros::Time(0));
      *p = Eigen::Vector3d(t.transform.translation.x, t.transform.translation.y, tf2::getYaw(t.transform.rotation));
      *stamp = t.header.stamp;
      return p->allFinite();
    } catch (const tf2::TransformException& e) {
      NODELET_WARN_THROTTLE(10.0, "local_explorer: no pose %s -> %s: %s", odom_frame_.c_str(), base_frame_.c_str(),
                            e.what());
      return false;
    }
  }

  void control() {
    Eigen::Vector3d p;
    ros::Time stamp;
    geometry_msgs::Twist cmd;
    const ros::Time now = ros::Time::now();
    {
      std::lock_guard<std::mutex> l(cmd_mutex_);
      if ((ros::WallTime::now() - last_operator_cmd_).toSec() < o_.operator_yield_time) {
        ++operator_yield_steps_;
        return;  // the operator drives
      }
    }
    bool halted;
    {
      std::lock_guard<std::mutex> l(mutex_);
      halted = halted_;
    }
    if (halted) {  // held still by the operator: zeros keep the MCU's watchdog content and the robot where it is
      send(cmd);
      std::lock_guard<std::mutex> l(cmd_mutex_);
      last_cmd_ = cmd, last_cmd_stamp_ = now, last_cmd_wall_ = ros::WallTime::now(), have_cmd_ = true;
      return;
    }
    if (!pose(&p, &stamp) || (now - stamp).toSec() > o_.max_pose_age) {
      ++stale_poses_;
      send(cmd);  // stop: no fresh pose
      return;
    }
    FollowCommand c;
    std::optional<DeploymentDecision> deploy;
    {
      std::lock_guard<std::mutex> l(mutex_);
      checkGoto(now.toSec(), p);
      // Teammates heard recently; priorities by name (the alphabetically first has the highest), the same order on
      // every robot without an exchange.
      std::vector<Eigen::Vector2d> mates;
      std::vector<bool> higher;
      for (const auto& [name, mate] : teammates_)
        if ((now - mate.second).toSec() <= o_.teammate_timeout)
          mates.push_back(mate.first), higher.push_back(name < agent_);
      explorer_->setTeammates(mates, higher);
      c = explorer_->step(now.toSec(), p);
      if (o_.deploy && !deploy_pending_ && tags_left_ > 0)
        deploy = explorer_->deployment(now.toSec(), p, released_positions_, tags_left_);
      last_pose_ = p;
    }
    cmd.linear.x = c.v;
    cmd.angular.z = c.omega;
    send(cmd);
    {
      std::lock_guard<std::mutex> l(cmd_mutex_);
      last_cmd_ = cmd;
      last_cmd_stamp_ = now;
      last_cmd_wall_ = ros::WallTime::now();
      have_cmd_ = true;
    }
    if (deploy && deploy->deploy) {
      {
        std::lock_guard<std::mutex> l(mutex_);
        deploy_pending_ = true;
      }
      enqueue([this, p, reason = deploy->reason] { release(p, reason); });
    }
  }

  // Worker: the service calls, one after another.
  void enqueue(std::function<void()> job) {
    {
      std::lock_guard<std::mutex> l(jobs_mutex_);
      if (jobs_.size() > 50) {
        ++jobs_dropped_;
        return;
      }
      jobs_.push_back(std::move(job));
    }
    jobs_cv_.notify_one();
  }

  void work() {
    for (;;) {
      std::function<void()> job;
      {
        std::unique_lock<std::mutex> l(jobs_mutex_);
        jobs_cv_.wait(l, [this] { return stopping_ || !jobs_.empty(); });
        if (stopping_) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      try {
        job();
      } catch (const std::exception& e) {  // a failed job loses its own data only
        NODELET_ERROR("local_explorer: a tag job failed: %s", e.what());
      }
    }
  }

  void release(const Eigen::Vector3d& p, const std::string& reason) {
    rescue_msgs::DeployTag srv;
    srv.request.agent = "";
    const bool ok = deploy_.call(srv) && srv.response.success;
    std::lock_guard<std::mutex> l(mutex_);
    if (!ok) {
      deploy_pending_ = false;
      ++deploy_failures_;
      if (srv.response.remaining == 0 && !srv.response.message.empty()) tags_left_ = 0;
      NODELET_WARN_THROTTLE(10.0, "local_explorer: deploy_tag failed: %s",
                            srv.response.message.empty() ? "no service" : srv.response.message.c_str());
      return;
    }
    tags_left_ = srv.response.remaining;
    ++deployed_;
    released_positions_.push_back(p.head<2>());
    awaiting_[srv.response.uid] = ros::Time::now() + ros::Duration(o_.deploy_verify_time);
    deploy_pending_ = false;
    NODELET_INFO("local_explorer: released tag %s (%s), %d left", srv.response.uid.c_str(), reason.c_str(), tags_left_);
  }

  // The robot's pose at the read in its odometry frame: the detection's own pose if it is given in that frame (the
  // reader's driver stamps it so), else tf at the read's stamp, else the latest.
  bool poseAtRead(const rescue_msgs::RfidDetection& d, Eigen::Vector3d* p) {
    if (d.header.frame_id == odom_frame_) {
      *p = Eigen::Vector3d(d.pose.pose.position.x, d.pose.pose.position.y, tf2::getYaw(d.pose.pose.orientation));
      return p->allFinite();
    }
    for (const ros::Time& at : {d.header.stamp, ros::Time(0)}) {
      try {
        const auto t = tf_buffer_->lookupTransform(odom_frame_, base_frame_, at);
        *p = Eigen::Vector3d(t.transform.translation.x, t.transform.translation.y, tf2::getYaw(t.transform.rotation));
        return p->allFinite();
      } catch (const tf2::TransformException&) {}
    }
    return false;
  }

  void onDetection(const rescue_msgs::RfidDetection::ConstPtr& d) {
    Eigen::Vector3d p;
    if (d->uid.empty() || !poseAtRead(*d, &p)) {
      std::lock_guard<std::mutex> l(mutex_);
      ++bad_detections_;
      return;
    }
    bool visit;
    {
      std::lock_guard<std::mutex> l(mutex_);
      if (awaiting_.erase(d->uid)) ++verified_;
      visit = explorer_->tagRead(d->uid, d->header.stamp.toSec(), p);
      if (goto_goal_ && d->uid == goto_uid_) endGoto(true, "read tag " + goto_uid_);
    }
    if (visit && o_.tag_memory) enqueue([this, uid = d->uid] { visitTag(uid); });
  }

  // Read the tag's pose-memory section, merge this robot's visits, write it back.
  void visitTag(const std::string& uid) {
    rescue_msgs::ReadTag rd;
    rd.request.uid = uid;
    rd.request.offset = rescue_common::kPoseMemorySectionOffset;
    rd.request.length = rescue_common::kPoseMemorySectionBytes;
    std::optional<PoseMemory> on_tag;
    if (!read_.call(rd) || !rd.response.success) {
      std::lock_guard<std::mutex> l(mutex_);
      ++read_failures_;  // out of reach already, or no reader: the visit still counts for this robot
    } else {
      std::string why;
      on_tag = PoseMemory::decode(rd.response.memory.data, &why);
      if (!on_tag) {
        std::lock_guard<std::mutex> l(mutex_);
        ++foreign_memories_;
        NODELET_WARN_THROTTLE(10.0, "local_explorer: tag %s holds no valid pose memory (%s); rewritten", uid.c_str(),
                              why.c_str());
      }
    }
    rescue_msgs::WriteTag wr;
    {
      std::lock_guard<std::mutex> l(mutex_);
      int dropped = 0;
      const auto merged = explorer_->memoryForVisit(uid, on_tag);
      if (!merged) {
        ++left_before_write_;
        return;
      }
      wr.request.data = merged->encode(rescue_common::kPoseMemorySectionBytes, &dropped);
      cells_dropped_ += dropped;
    }
    wr.request.uid = uid;
    wr.request.offset = rescue_common::kPoseMemorySectionOffset;
    const bool ok = write_.call(wr) && wr.response.success;
    std::lock_guard<std::mutex> l(mutex_);
    ++(ok ? writes_ : write_failures_);
  }

  void publishMarkers() {
    visualization_msgs::MarkerArray ma;
    nav_msgs::Path path;
    rescue_msgs::ExplorationTarget target;
    const ros::Time now = ros::Time::now();
    {
      std::lock_guard<std::mutex> l(mutex_);
      const ExplorerStatus& s = explorer_->status();
      path.header.frame_id = odom_frame_;
      path.header.stamp = now;
      for (const auto& q : s.path) {
        geometry_msgs::PoseStamped ps;
        ps.header = path.header;
        ps.pose.position.x = q.x();
        ps.pose.position.y = q.y();
        ps.pose.orientation.w = 1.0;
        path.poses.push_back(ps);
      }
      auto marker = [&](const std::string& ns, int type) {
        visualization_msgs::Marker m;
        m.header.frame_id = odom_frame_;
        m.header.stamp = now;
        m.ns = agent_ + "/" + ns;
        m.type = type;
        m.pose.orientation.w = 1.0;
        m.color.a = 1.0;
        return m;
      };
      auto frontiers = marker("frontiers", visualization_msgs::Marker::SPHERE_LIST);  // one per frontier piece
      frontiers.scale.x = frontiers.scale.y = frontiers.scale.z = 0.15;
      frontiers.color.r = 1.0, frontiers.color.g = 0.6;
      for (const auto& f : s.frontiers) {
        geometry_msgs::Point pt;
        pt.x = f.centroid.x();
        pt.y = f.centroid.y();
        frontiers.points.push_back(pt);
      }
      ma.markers.push_back(frontiers);
      auto goal = marker("target", visualization_msgs::Marker::SPHERE);
      goal.scale.x = goal.scale.y = goal.scale.z = 0.25;
      goal.color.r = 0.1, goal.color.g = 1.0, goal.color.b = 0.2;
      if (s.target) {
        goal.pose.position.x = s.target->x();
        goal.pose.position.y = s.target->y();
        target.header = path.header;
        target.robot = agent_;
        target.type = s.mode == ExplorerStatus::GLOBAL_TASK ? rescue_msgs::ExplorationTarget::RFID
                                                            : rescue_msgs::ExplorationTarget::FRONTIER;
        target.pose = goal.pose;
      } else {
        goal.action = visualization_msgs::Marker::DELETE;
      }
      ma.markers.push_back(goal);
      auto memory = marker("tag_memory", visualization_msgs::Marker::CUBE_LIST);
      memory.scale.x = memory.scale.y = 0.9 * explorer_->options().memory.resolution;
      memory.scale.z = 0.01;
      int id = 0;
      for (const auto& v : explorer_->visitedPoses()) {
        geometry_msgs::Point pt;
        pt.x = v.position.x();
        pt.y = v.position.y();
        memory.points.push_back(pt);
        std_msgs::ColorRGBA col;
        col.a = 0.5;
        col.b = 1.0;
        col.r = std::min(1.0, v.count / 10.0);  // blue: visited once, magenta: often
        memory.colors.push_back(col);
      }
      ma.markers.push_back(memory);
      for (const auto& [uid, tag] : explorer_->lrs()) {
        auto t = marker("lrs", visualization_msgs::Marker::CYLINDER);
        t.id = id++;
        t.pose.position.x = tag.position.x();
        t.pose.position.y = tag.position.y();
        t.scale.x = t.scale.y = 0.12;
        t.scale.z = 0.05;
        t.color.r = 1.0, t.color.g = 1.0;
        t.lifetime = ros::Duration(2.0 * o_.marker_period + 0.5);
        ma.markers.push_back(t);
      }
      auto trail = marker("trail", visualization_msgs::Marker::LINE_STRIP);
      trail.scale.x = 0.03;
      trail.color.r = 0.3, trail.color.g = 0.6, trail.color.b = 1.0, trail.color.a = 0.7;
      for (const auto& q : explorer_->trail()) {
        geometry_msgs::Point pt;
        pt.x = q.x();
        pt.y = q.y();
        trail.points.push_back(pt);
      }
      if (trail.points.size() >= 2) ma.markers.push_back(trail);
    }
    path_pub_.publish(path);
    if (!target.robot.empty()) target_pub_.publish(target);
    marker_pub_.publish(ma);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& d) {
    std::lock_guard<std::mutex> l(mutex_);
    const ExplorerStatus& s = explorer_->status();
    using diagnostic_msgs::DiagnosticStatus;
    const bool warn = bad_grids_ > 0 || write_failures_ > 0 || foreign_memories_ > 0 || deploy_failures_ > 0 ||
                      s.mode == ExplorerStatus::WAITING;
    d.summary(warn ? DiagnosticStatus::WARN : DiagnosticStatus::OK,
              std::string(explorerModeName(s.mode)) + (s.note.empty() ? "" : ": " + s.note));
    d.add("mode", explorerModeName(s.mode));
    d.add("command", followStateName(s.command.state));
    d.add("frontiers", s.frontiers.size());
    d.add("target choices", s.choices);
    d.add("plan failures", s.plan_failures);
    d.add("grids received", grids_);
    d.add("malformed grids dropped", bad_grids_);
    d.add("stale poses (stopped)", stale_poses_);
    d.add("tags in the local set", explorer_->lrs().size());
    d.add("tag memories written", writes_);
    d.add("tag writes failed", write_failures_);
    d.add("tag reads failed", read_failures_);
    d.add("tags with foreign or corrupt memory", foreign_memories_);
    d.add("memory cells left out (full section)", cells_dropped_);
    d.add("tags released", deployed_);
    d.add("released tags read back", verified_);
    d.add("releases failed", deploy_failures_);
    d.add("tags left", tags_left_);
    d.add("bad detections dropped", bad_detections_);
    d.add("tags left behind before their write", left_before_write_);
    d.add("service jobs dropped (queue full)", jobs_dropped_);
    d.add("operator", halted_ ? std::string("stopped") : last_operator_note_);
    d.add("operator commands", operator_commands_);
    d.add("operator commands refused", operator_rejected_);
    d.add("control steps yielded to the operator's drive commands", operator_yield_steps_);
    d.add("global tasks received", goto_received_);
    d.add("global tasks accomplished", goto_accomplished_);
    d.add("global tasks failed", goto_failed_);
    d.add("topological maps in a foreign frame (dropped)", bad_graphs_);
    d.add("teammates known", teammates_.size());
    d.add("teammate poses dropped (frame, NaN)", bad_teammates_);
    d.add("priority shuffles (took precedence)", explorer_->priorityShuffles());
  }

  using GotoServer = actionlib::SimpleActionServer<rescue_msgs::GotoRfidAction>;
  LocalExplorerNodeOptions o_;
  std::string prefix_, agent_, odom_frame_, base_frame_;
  std::unique_ptr<GotoServer> goto_;
  std::map<std::string, Eigen::Vector2d> tag_positions_;
  std::optional<Eigen::Vector2d> goto_goal_;
  std::string goto_uid_;
  bool halted_ = false;  // STOP from the operator, until "explore" or a target
  std::string last_operator_note_;
  long operator_commands_ = 0, operator_rejected_ = 0;
  std::atomic<long> operator_yield_steps_{0};
  ros::WallTime last_operator_cmd_;
  ros::Subscriber operator_sub_, high_level_sub_;
  double goto_no_path_since_ = -1.0;
  long goto_received_ = 0, goto_accomplished_ = 0, goto_failed_ = 0, bad_graphs_ = 0, bad_teammates_ = 0;
  std::map<std::string, std::pair<Eigen::Vector2d, ros::Time>> teammates_;
  ros::Subscriber topo_sub_, mates_sub_;
  ros::Publisher frontier_pub_;
  ros::Timer report_timer_;
  std::unique_ptr<LocalExplorer> explorer_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher cmd_pub_, path_pub_, target_pub_, marker_pub_;
  ros::Subscriber grid_sub_, det_sub_;
  ros::ServiceClient read_, write_, deploy_;
  ros::Timer control_timer_;
  ros::WallTimer marker_timer_, keepalive_timer_;
  std::mutex cmd_mutex_;
  geometry_msgs::Twist last_cmd_;
  ros::Time last_cmd_stamp_;
  ros::WallTime last_cmd_wall_;
  bool have_cmd_ = false;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  std::mutex mutex_;
  Eigen::Vector3d last_pose_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector2d> released_positions_;
  std::map<std::string, ros::Time> awaiting_;
  bool deploy_pending_ = false;
  int tags_left_ = 1 << 20;  // unknown until the first release answers
  long grids_ = 0, bad_grids_ = 0, stale_poses_ = 0, writes_ = 0, write_failures_ = 0, read_failures_ = 0;
  long foreign_memories_ = 0, cells_dropped_ = 0, deployed_ = 0, verified_ = 0, deploy_failures_ = 0;
  long bad_detections_ = 0, left_before_write_ = 0;
  // Worker.
  std::thread worker_;
  std::mutex jobs_mutex_;
  std::condition_variable jobs_cv_;
  std::deque<std::function<void()>> jobs_;
  bool stopping_ = false;
  std::atomic<long> jobs_dropped_{0};
};

}  // namespace rescue_explore

PLUGINLIB_EXPORT_CLASS(rescue_explore::LocalExplorerNodelet, nodelet::Nodelet)
