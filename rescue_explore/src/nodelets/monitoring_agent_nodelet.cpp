// The monitoring agent at the station (thesis 6.4.3; rescue_explore/monitoring_agent.h). For each robot of `robots`
// it hears "/<robot>/topo_graph", "/<robot>/robot_rfid_position" and "/<robot>/explore/frontier_tags", and sends
// global tasks tag by tag with the GotoRfid action "/<robot>/explore/goto_rfid" (ACCOMPLISHED / FAILURE come back
// as its result). Out: "monitor/plan" (rescue_msgs/MultiRobotPlan, the active plans), "monitor_cmd"
// (rescue_msgs/MonitorCommand, every order), "monitor/markers" (one colour per robot), diagnostics. Without it, or
// without its radio, the robots just go on exploring locally.
#include <map>
#include <memory>
#include <mutex>

#include <actionlib/client/simple_action_client.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <rescue_msgs/FrontierTags.h>
#include <rescue_msgs/GotoRfidAction.h>
#include <rescue_msgs/MonitorCommand.h>
#include <rescue_msgs/MultiRobotPlan.h>
#include <rescue_msgs/RadioLinks.h>
#include <rescue_msgs/RobotRfidPosition.h>

#include "rescue_common/ros_parameters.h"
#include "rescue_explore/monitoring_agent.h"
#include "rescue_explore/node_options.h"
#include "topo_graph_message.h"

namespace rescue_explore {

class MonitoringAgentNodelet : public nodelet::Nodelet {
  using Client = actionlib::SimpleActionClient<rescue_msgs::GotoRfidAction>;

 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    o_ = rescue_common::loadParameters(pnh, monitoringAgentParameters());
    MonitoringOptions mo = o_.monitor;
    mo.planner.solver = solverFromName(o_.solver);
    agent_.reset(new MonitoringAgent(mo));
    plan_pub_ = nh.advertise<rescue_msgs::MultiRobotPlan>("monitor/plan", 2, true);
    cmd_pub_ = nh.advertise<rescue_msgs::MonitorCommand>("monitor_cmd", 20);
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("monitor/markers", 2);
    for (const auto& robot : o_.robots) {
      subs_.push_back(nh.subscribe<rescue_msgs::RfidGraph>(
          "/" + robot + "/topo_graph", 2,
          [this, robot](const rescue_msgs::RfidGraph::ConstPtr& g) { onGraph(robot, *g); }));
      subs_.push_back(nh.subscribe<rescue_msgs::RobotRfidPosition>(
          "/" + robot + "/robot_rfid_position", 10, [this, robot](const rescue_msgs::RobotRfidPosition::ConstPtr& p) {
            std::lock_guard<std::mutex> l(mutex_);
            if (p->uid.empty()) return;
            agent_->robotAt(robot, p->uid, ros::Time::now().toSec());
          }));
      subs_.push_back(nh.subscribe<rescue_msgs::FrontierTags>(
          "/" + robot + "/explore/frontier_tags", 10, [this, robot](const rescue_msgs::FrontierTags::ConstPtr& f) {
            std::lock_guard<std::mutex> l(mutex_);
            if (f->uids.size() != f->frontier.size()) {
              ++malformed_;
              return;
            }
            for (size_t k = 0; k < f->uids.size(); ++k) agent_->setFrontier(f->uids[k], f->frontier[k]);
            agent_->setExhausted(robot, f->exhausted);
          }));
      clients_[robot].reset(new Client(nh, "/" + robot + "/explore/goto_rfid", true));
    }
    if (!o_.radio_links_topic.empty())
      radio_sub_ = nh.subscribe(o_.radio_links_topic, 5, &MonitoringAgentNodelet::onRadio, this);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID("station");
    diagnostics_->add("monitoring agent", this, &MonitoringAgentNodelet::diagnose);
    timer_ = nh.createTimer(ros::Duration(o_.update_period), [this](const ros::TimerEvent&) { update(); });
    NODELET_INFO("monitoring_agent: %zu robots, %s, every %.0f s, %d hops", o_.robots.size(), o_.solver.c_str(),
                 o_.monitor.period, o_.monitor.hop_threshold);
  }

 private:
  void onGraph(const std::string& robot, const rescue_msgs::RfidGraph& g) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!reachable(robot)) return;
    const long before = refused_;
    map_.merge(fromGraphMessage(g, &refused_));
    agent_->setMap(map_);
    // Tag positions per robot (its odom frame) for the plan markers.
    auto& pos = positions_[robot];
    frames_[robot] = g.header.frame_id;
    for (const auto& n : g.nodes)
      if (std::isfinite(n.pose.x) && std::isfinite(n.pose.y)) pos[n.uid] = Eigen::Vector2d(n.pose.x, n.pose.y);
    if (refused_ > before)
      NODELET_WARN_THROTTLE(10.0, "monitoring_agent: malformed edges from %s dropped", robot.c_str());
  }

  void onRadio(const rescue_msgs::RadioLinks::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    linked_.clear();
    for (const auto& link : m->links) {
      if (!link.connected) continue;
      if (link.a == "station") linked_.insert(link.b);
      if (link.b == "station") linked_.insert(link.a);
    }
    have_radio_ = true;
  }

  bool reachable(const std::string& robot) const {
    return o_.radio_links_topic.empty() || (have_radio_ && linked_.count(robot));
  }

  void update() {
    std::vector<MonitorOrder> orders;
    {
      std::lock_guard<std::mutex> l(mutex_);
      orders.swap(pending_);
      const auto more = agent_->update(ros::Time::now().toSec());
      orders.insert(orders.end(), more.begin(), more.end());
    }
    execute(orders);
    publishPlan();
    diagnostics_->update();
  }

  void execute(const std::vector<MonitorOrder>& orders) {
    for (const auto& order : orders) {
      rescue_msgs::MonitorCommand c;
      c.header.stamp = ros::Time::now();
      c.robot = order.robot;
      c.target_uid = order.uid;
      auto client = clients_.find(order.robot);
      if (client == clients_.end()) continue;
      if (order.type == MonitorOrder::GOTO_RFID) {
        c.type = rescue_msgs::MonitorCommand::GOTO_RFID;
        rescue_msgs::GotoRfidGoal goal;
        goal.uid = order.uid;
        const std::string robot = order.robot, uid = order.uid;
        client->second->sendGoal(goal, [this, robot, uid](const actionlib::SimpleClientGoalState& state,
                                                          const rescue_msgs::GotoRfidResultConstPtr& result) {
          onResult(robot, uid, state, result);
        });
        NODELET_INFO("monitoring_agent: %s -> tag %s (%s)", robot.c_str(), uid.c_str(), order.reason.c_str());
      } else {
        c.type = order.type == MonitorOrder::STOP ? rescue_msgs::MonitorCommand::STOP
                                                  : rescue_msgs::MonitorCommand::GLOBAL_PLAN_TERMINATION;
        // The robot's last step has ended (or timed out): nothing may still drive it.
        if (client->second->isServerConnected()) client->second->cancelAllGoals();
        NODELET_INFO("monitoring_agent: %s back to local exploration (%s)", order.robot.c_str(), order.reason.c_str());
      }
      cmd_pub_.publish(c);
    }
  }

  void onResult(const std::string& robot, const std::string& uid, const actionlib::SimpleClientGoalState& state,
                const rescue_msgs::GotoRfidResultConstPtr& result) {
    if (state == actionlib::SimpleClientGoalState::PREEMPTED || state == actionlib::SimpleClientGoalState::RECALLED)
      return;  // cancelled by us
    const bool ok = state == actionlib::SimpleClientGoalState::SUCCEEDED && result &&
                    result->status == rescue_msgs::GotoRfidResult::ACCOMPLISHED;
    std::lock_guard<std::mutex> l(mutex_);
    if (!ok)
      NODELET_WARN("monitoring_agent: %s failed to reach %s: %s", robot.c_str(), uid.c_str(),
                   result ? result->reason.c_str() : state.toString().c_str());
    // Sent from the timer, not from inside the action client's own callback (a new goal there is unreliable).
    const auto orders = agent_->taskStatus(robot, uid, ok, ros::Time::now().toSec());
    pending_.insert(pending_.end(), orders.begin(), orders.end());
  }

  void publishPlan() {
    rescue_msgs::MultiRobotPlan plan;
    visualization_msgs::MarkerArray ma;
    std::lock_guard<std::mutex> l(mutex_);
    plan.header.stamp = ros::Time::now();
    const auto active = agent_->activePlans();
    int k = 0;
    for (const auto& robot : o_.robots) {
      visualization_msgs::Marker m;
      m.header.stamp = plan.header.stamp;
      m.header.frame_id = frames_.count(robot) ? frames_[robot] : "map";
      m.ns = "monitor/" + robot;
      m.type = visualization_msgs::Marker::LINE_STRIP;
      m.pose.orientation.w = 1.0;
      m.scale.x = 0.08;
      // One colour per robot (hue steps of 0.3 around the wheel).
      const double h = std::fmod(0.3 * k++, 1.0) * 6.0;
      const double x = 1.0 - std::fabs(std::fmod(h, 2.0) - 1.0);
      const double rgb[6][3] = {{1, x, 0}, {x, 1, 0}, {0, 1, x}, {0, x, 1}, {x, 0, 1}, {1, 0, x}};
      m.color.r = rgb[static_cast<int>(h) % 6][0], m.color.g = rgb[static_cast<int>(h) % 6][1];
      m.color.b = rgb[static_cast<int>(h) % 6][2], m.color.a = 0.9;
      const auto it = active.find(robot);
      if (it == active.end()) {
        m.action = visualization_msgs::Marker::DELETE;
      } else {
        rescue_msgs::SingleRobotPlan p;
        p.robot = robot;
        p.uids = it->second;
        plan.plans.push_back(p);
        for (const auto& uid : it->second) {
          const auto q = positions_[robot].find(uid);
          if (q == positions_[robot].end()) continue;
          geometry_msgs::Point pt;
          pt.x = q->second.x(), pt.y = q->second.y(), pt.z = 0.1;
          m.points.push_back(pt);
        }
        if (m.points.size() < 2) m.action = visualization_msgs::Marker::DELETE;
      }
      ma.markers.push_back(m);
    }
    plan.cost = agent_->stats().last_cost;
    plan.conflicts = static_cast<uint32_t>(agent_->stats().conflicts);
    plan_pub_.publish(plan);
    marker_pub_.publish(ma);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& d) {
    std::lock_guard<std::mutex> l(mutex_);
    const MonitoringStats& s = agent_->stats();
    using diagnostic_msgs::DiagnosticStatus;
    d.summary(malformed_ + refused_ > 0 || s.lost > 0 ? DiagnosticStatus::WARN : DiagnosticStatus::OK,
              std::to_string(agent_->robots().size()) + " robots heard, " +
                  std::to_string(agent_->activePlans().size()) + " on a global task");
    d.add("robots heard", agent_->robots().size());
    d.add("frontier tags", agent_->frontierTags().size());
    d.add("graph vertices", agent_->graph().size());
    d.add("evaluations", s.evaluations);
    d.add("plans issued", s.plans);
    d.add("robots sent out", s.robots_planned);
    d.add("conflicts in issued plans", s.conflicts);
    d.add("steps accomplished", s.accomplished);
    d.add("steps failed (tags removed)", s.failures);
    d.add("steps timed out", s.timeouts);
    d.add("robots lost", s.lost);
    d.add("last plan cost (m)", s.last_cost);
    d.add("last solve time (s)", s.last_solve_s);
    d.add("malformed frontier reports", malformed_);
    d.add("malformed edges dropped", refused_);
  }

  MonitoringAgentNodeOptions o_;
  std::unique_ptr<MonitoringAgent> agent_;
  TopologicalMap map_;
  std::map<std::string, std::map<std::string, Eigen::Vector2d>> positions_;
  std::map<std::string, std::string> frames_;
  std::map<std::string, std::unique_ptr<Client>> clients_;
  ros::Publisher plan_pub_, cmd_pub_, marker_pub_;
  std::vector<ros::Subscriber> subs_;
  ros::Subscriber radio_sub_;
  ros::Timer timer_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  std::mutex mutex_;
  std::set<std::string> linked_;
  std::vector<MonitorOrder> pending_;  // orders caused by action results, sent at the next update
  bool have_radio_ = false;
  long malformed_ = 0, refused_ = 0;
};

}  // namespace rescue_explore

PLUGINLIB_EXPORT_CLASS(rescue_explore::MonitoringAgentNodelet, nodelet::Nodelet)
