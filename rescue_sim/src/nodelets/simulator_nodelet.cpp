// ROS wrapper of rescue_sim::Simulator: runs the scenario in its own thread, publishes every sensor on the real
// drivers' topics, ground truth under /sim, and /clock; takes cmd_vel, goals and the tag services per agent.
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <rescue_msgs/DeployTag.h>
#include <rescue_msgs/LurkerCommand.h>
#include <rescue_msgs/PaceReport.h>
#include <rescue_msgs/ReadTag.h>
#include <rescue_msgs/WriteTag.h>

#include "rescue_common/ros_parameters.h"
#include "rescue_sim/node_options.h"
#include "rescue_sim/ros_bridge.h"

namespace rescue_sim {

// Publishes the bridge's messages and remembers the stamp of the last message sent on each topic (for pacing).
class PublisherWriter {
 public:
  explicit PublisherWriter(ros::NodeHandle nh) : nh_(nh) {}
  template <class M>
  void advertise(const std::string& topic, bool latch = false) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!pubs_.count(topic)) pubs_[topic].pub = nh_.advertise<M>(topic, 200, latch);
  }
  template <class M>
  void write(const std::string& topic, const M& msg, const ros::Time& stamp) {
    ros::Publisher* p;
    {
      std::lock_guard<std::mutex> l(mutex_);
      auto it = pubs_.find(topic);
      if (it == pubs_.end()) {
        it = pubs_.emplace(topic, Topic()).first;
        it->second.pub = nh_.advertise<M>(topic, 200);
      }
      it->second.last_sent = stamp.toSec();
      if (it->second.first_sent <= 0.0) it->second.first_sent = it->second.last_sent;
      p = &it->second.pub;
    }
    p->publish(msg);
  }
  bool has(const std::string& topic) const {
    std::lock_guard<std::mutex> l(mutex_);
    return pubs_.count(topic) != 0;
  }
  uint32_t subscribers(const std::string& topic) const {
    std::lock_guard<std::mutex> l(mutex_);
    auto it = pubs_.find(topic);
    return it == pubs_.end() ? 0 : it->second.pub.getNumSubscribers();
  }
  // s (ROS time) of the first and the last message on the topic; 0 if none yet.
  std::pair<double, double> sent(const std::string& topic) const {
    std::lock_guard<std::mutex> l(mutex_);
    auto it = pubs_.find(topic);
    return it == pubs_.end() ? std::make_pair(0.0, 0.0) : std::make_pair(it->second.first_sent, it->second.last_sent);
  }

 private:
  struct Topic {
    ros::Publisher pub;
    double first_sent = 0.0, last_sent = 0.0;
  };
  ros::NodeHandle nh_;
  mutable std::mutex mutex_;
  std::map<std::string, Topic> pubs_;
};

class SimulatorNodelet : public nodelet::Nodelet {
 public:
  ~SimulatorNodelet() override {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    ros::NodeHandle nh = getNodeHandle();
    options_ = rescue_common::loadParameters(pnh, simulatorParameters());
    SimulatorNodeOptions& o = options_;
    if (o.scenario.empty())
      throw std::runtime_error("rescue_sim: parameter ~scenario (path of a scenario YAML) is required");
    try {
      Scenario sc = loadScenario(o.scenario);
      if (o.seed >= 0) sc.seed = static_cast<uint64_t>(o.seed);
      if (o.duration > 0) sc.duration = o.duration;
      for (const std::string& from : applyDescriptions(&sc, true))
        NODELET_INFO("rescue_sim: sensor mounts of %s", from.c_str());
      map_.reset(new OccupancyMap(OccupancyMap::loadYaml(sc.map_yaml)));
      sim_.reset(new Simulator(sc, *map_));
    } catch (const std::exception& e) {
      NODELET_FATAL("rescue_sim: %s", e.what());
      throw;  // the nodelet does not load: roslaunch shows the reason
    }
    writer_.reset(new PublisherWriter(nh));
    sink_.reset(
        new BridgeSink<PublisherWriter>(*writer_, *sim_, o.publish_images, o.publish_truth_tf, o.publish_side_images));
    std::set<std::string> truth_odom;
    for (const std::string& a : o.truth_odom_agents) {
      if (sim_->agentIndex(a) < 0)
        NODELET_WARN("rescue_sim: truth_odom_agents names '%s', which is not in the scenario", a.c_str());
      else
        truth_odom.insert(a);
    }
    sink_->setTruthOdometry(truth_odom);
    std::set<std::string> device_agents;
    for (const std::string& a : o.device_agents) {
      if (sim_->agentIndex(a) < 0)
        NODELET_WARN("rescue_sim: device_agents names '%s', which is not in the scenario", a.c_str());
      else if (sim_->agentSpec(sim_->agentIndex(a)).type == AgentSpec::PEDESTRIAN)
        NODELET_WARN("rescue_sim: '%s' is a responder; it has no emulated devices", a.c_str());
      else
        device_agents.insert(a);
    }
    sink_->setDeviceAgents(device_agents);
    advertiseAll(nh);

    // The robots' internal transforms (base_link -> sensors) are their robot_state_publishers' (rescue_description),
    // as on a real robot; the simulator only places the agents.
    if (o.publish_start_transforms) static_tf_.sendTransform(startTransforms(*sim_));
    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("/sim/map", 1, true);
    map_pub_.publish(toMsg(*map_, sim_->time()));
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("/sim/markers", 1, true);
    markers_pub_.publish(worldMarkers(*sim_));

    for (size_t i = 0; i < sim_->agentCount(); ++i) {
      const std::string a = "/" + sim_->agentSpec(i).name;
      // Commands and the tag services of an agent with emulated devices reach the simulator through its emulators.
      const std::string d = sink_->deviceTopic(sim_->agentSpec(i).name, "");
      subs_.push_back(
          nh.subscribe<geometry_msgs::Twist>(d + "cmd_vel", 10, [this, i](const geometry_msgs::Twist::ConstPtr& m) {
            if (!std::isfinite(m->linear.x) || !std::isfinite(m->angular.z)) {
              NODELET_WARN_THROTTLE(5.0, "rescue_sim: ignored a non-finite cmd_vel");
              return;
            }
            CallerLock l(*this);
            sim_->commandVelocity(i, m->linear.x, m->angular.z);
          }));
      if (sim_->agentSpec(i).type == AgentSpec::LURKER)
        subs_.push_back(nh.subscribe<rescue_msgs::LurkerCommand>(
            d + "lurker_cmd", 10, [this, i](const rescue_msgs::LurkerCommand::ConstPtr& m) {
              CallerLock l(*this);
              sim_->commandLurker(i, m->left_track, m->right_track, m->front_flipper, m->rear_flipper);
            }));
      subs_.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
          a + "/goal", 10, [this, i](const geometry_msgs::PoseStamped::ConstPtr& m) {
            if (m->header.frame_id != "map" && !m->header.frame_id.empty()) {
              NODELET_WARN("rescue_sim: goals must be in frame map, got '%s'", m->header.frame_id.c_str());
              return;
            }
            CallerLock l(*this);
            if (!sim_->commandGoal(i, m->pose.position.x, m->pose.position.y))
              NODELET_WARN("rescue_sim: %s has no path to (%.2f, %.2f)", sim_->agentSpec(i).name.c_str(),
                           m->pose.position.x, m->pose.position.y);
          }));
      services_.push_back(nh.advertiseService<rescue_msgs::DeployTag::Request, rescue_msgs::DeployTag::Response>(
          d + "deploy_tag", [this, i](rescue_msgs::DeployTag::Request&, rescue_msgs::DeployTag::Response& res) {
            CallerLock l(*this);
            const Simulator::DeployResult r = sim_->deployTag(i, sink_.get());
            res.success = r.success;
            res.uid = r.uid;
            res.remaining = static_cast<uint16_t>(r.remaining);
            res.message = r.message;
            markers_dirty_ = true;
            return true;
          }));
      services_.push_back(nh.advertiseService<rescue_msgs::ReadTag::Request, rescue_msgs::ReadTag::Response>(
          d + "rfid/read", [this, i](rescue_msgs::ReadTag::Request& req, rescue_msgs::ReadTag::Response& res) {
            CallerLock l(*this);
            res.success = sim_->readTag(i, req.uid, req.offset, req.length, &res.memory.data, &res.message);
            res.memory.header.stamp = toRosTime(sim_->time());
            res.memory.uid = req.uid;
            res.memory.capacity_bytes = static_cast<uint16_t>(sim_->scenario().tag_memory_bytes);
            res.memory.block_size = static_cast<uint16_t>(sim_->scenario().tag_block_size);
            res.memory.offset = req.offset;
            return true;
          }));
      services_.push_back(nh.advertiseService<rescue_msgs::WriteTag::Request, rescue_msgs::WriteTag::Response>(
          d + "rfid/write", [this, i](rescue_msgs::WriteTag::Request& req, rescue_msgs::WriteTag::Response& res) {
            CallerLock l(*this);
            int written = 0;
            res.success = sim_->writeTag(i, req.uid, req.offset, req.data, &written, &res.message);
            res.written = static_cast<uint16_t>(written);
            return true;
          }));
    }
    if (o.pace) pace_sub_ = nh.subscribe("/sim/pace", 1000, &SimulatorNodelet::onPace, this);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID("rescue_sim");
    diagnostics_->add("simulator", this, &SimulatorNodelet::diagnose);
    diag_timer_ =
        nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    NODELET_INFO("rescue_sim: scenario '%s', %zu agents, %.0f s, %s%s", sim_->scenario().name.c_str(),
                 sim_->agentCount(), sim_->scenario().duration,
                 o.realtime_factor > 0 ? ("at most x" + std::to_string(o.realtime_factor) + " real time").c_str()
                                       : "as fast as possible",
                 o.pace ? ", paced by its consumers" : "");
    running_ = true;
    thread_ = std::thread(&SimulatorNodelet::loop, this);
  }

 private:
  void advertiseAll(ros::NodeHandle&) {
    PublisherWriter& w = *writer_;
    w.advertise<rosgraph_msgs::Clock>("/clock");
    w.advertise<rescue_msgs::RadioLinks>("/sim/radio");
    w.advertise<rescue_msgs::RfidDetection>("/sim/tag_drops");
    w.advertise<tf2_msgs::TFMessage>("/tf");
    for (size_t i = 0; i < sim_->agentCount(); ++i) {
      const AgentSpec& a = sim_->agentSpec(i);
      const std::string p = "/" + a.name + "/";
      w.advertise<nav_msgs::Odometry>("/sim/" + a.name + "/ground_truth");
      w.advertise<sensor_msgs::Imu>(sink_->deviceTopic(a.name, "imu/data"));
      w.advertise<rescue_msgs::RfidDetection>(sink_->deviceTopic(a.name, "rfid/detections"));
      for (const LaserSpec& l : a.lasers) w.advertise<sensor_msgs::LaserScan>(sink_->deviceTopic(a.name, l.name));
      if (a.type == AgentSpec::ZERG)
        w.advertise<rescue_msgs::WheelEncoders>(sink_->deviceTopic(a.name, "wheel_encoders"));
      if (a.type != AgentSpec::PEDESTRIAN) {
        w.advertise<rescue_msgs::McuState>(sink_->deviceTopic(a.name, "mcu_state"));
        if (a.type == AgentSpec::LURKER)
          w.advertise<sensor_msgs::JointState>(sink_->deviceTopic(a.name, "joint_states"));
        if (options_.publish_images && sim_->scenario().camera.enabled) {
          w.advertise<sensor_msgs::Image>(p + "camera_color/image_raw");
          w.advertise<sensor_msgs::Image>(p + "camera_thermal/image_raw");
          w.advertise<sensor_msgs::CameraInfo>(p + "camera_color/camera_info");
          w.advertise<sensor_msgs::CameraInfo>(p + "camera_thermal/camera_info");
        }
        if (a.type == AgentSpec::LURKER && options_.publish_side_images && sim_->scenario().camera.side_enabled)
          w.advertise<sensor_msgs::Image>(p + "camera_side/image_raw");
      }
    }
  }

  void loop() {
    const auto start_wait = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.start_delay);
    while (running_ && ros::ok() && std::chrono::steady_clock::now() < start_wait)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    waitForConsumers();
    const auto wall0 = std::chrono::steady_clock::now();
    const double sim0 = sim_->elapsed();
    double next_markers = 0.0;
    int reported_tenth = 0;
    while (running_ && ros::ok()) {
      {
        std::lock_guard<std::mutex> l(sim_mutex_);
        if (sim_->finished()) break;
        const size_t tags = sim_->tags().size();
        sim_->step(*sink_);
        if (tags != sim_->tags().size()) markers_dirty_ = true;
        if (markers_dirty_ || sim_->elapsed() >= next_markers) {
          markers_pub_.publish(worldMarkers(*sim_));
          markers_dirty_ = false;
          next_markers = sim_->elapsed() + options_.markers_period;
        }
        sim_elapsed_ = sim_->elapsed();
        const int tenth = static_cast<int>(10.0 * sim_->elapsed() / sim_->scenario().duration);
        if (tenth > reported_tenth) {
          reported_tenth = tenth;
          NODELET_INFO(
              "rescue_sim: %3d %% of the scenario (%.0f of %.0f s sim time, %.1f x real time, %zu tags placed)",
              10 * tenth, sim_->elapsed(), sim_->scenario().duration, achieved_factor_.load(), sim_->tags().size());
        }
      }
      // Let waiting callbacks in before the next step (a few ms at most: the simulation must go on).
      for (int k = 0; k < 50 && callers_waiting_.load() > 0; ++k)
        std::this_thread::sleep_for(std::chrono::microseconds(100));
      if (options_.pace) paceWait();
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      if (wall > 0) achieved_factor_ = (sim_elapsed_ - sim0) / wall;
      if (options_.realtime_factor > 0) {
        const double ahead = (sim_elapsed_ - sim0) / options_.realtime_factor - wall;
        if (ahead > 0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
      }
    }
    finished_ = true;
    NODELET_INFO("rescue_sim: scenario finished after %.1f s of sim time (%.1f x real time)", sim_elapsed_.load(),
                 achieved_factor_.load());
    if (options_.shutdown_when_finished) {
      std::this_thread::sleep_for(std::chrono::seconds(1));  // let the last messages go out
      ros::requestShutdown();
    }
  }

  // A consumer's progress (rescue_common/ros_pace.h).
  struct Consumer {
    std::string sim_topic;  // what the simulator sends that this input follows; empty: not paced (only registered)
    double reported = 0.0;  // s, ROS time of the newest input processed (0: nothing yet)
    bool active = false;    // waited for: connected before the first step, or since it processed a message
    double max_lead = -1.0;
    std::chrono::steady_clock::time_point caught_up;  // when it last was within its lead
    double stalled_at = -1.0;  // >= 0: held the simulator too long at this stamp; not waited for until it moves on
  };

  // The simulator's own topic an input follows: the same name, or an emulated device's stream whose driver keeps
  // the device's stamps (scans, IMU, encoders: /<agent>/scan is /<agent>/device/scan's). Not the RFID reader's
  // detections: the driver stamps its own inventories.
  std::string simTopicOf(const std::string& topic) const {
    if (writer_->has(topic)) return topic;
    const size_t slash = topic.find('/', 1);
    if (slash == std::string::npos) return "";
    const std::string rest = topic.substr(slash + 1);
    if (rest != "scan" && rest != "scan_tilt" && rest != "imu/data" && rest != "wheel_encoders") return "";
    const std::string device = topic.substr(0, slash) + "/device/" + rest;
    return writer_->has(device) ? device : "";
  }

  void onPace(const rescue_msgs::PaceReport::ConstPtr& m) {
    std::lock_guard<std::mutex> l(pace_mutex_);
    auto key = std::make_pair(m->node, m->topic);
    auto it = consumers_.find(key);
    if (it == consumers_.end()) {
      Consumer c;
      c.sim_topic = simTopicOf(m->topic);
      c.caught_up = std::chrono::steady_clock::now();
      it = consumers_.emplace(key, c).first;
      NODELET_INFO("rescue_sim: %s paces the simulator on %s%s", m->node.c_str(), m->topic.c_str(),
                   c.sim_topic.empty() ? " (not a stream of the simulator's: registered only)" : "");
    }
    it->second.max_lead = m->max_lead;
    it->second.reported = std::max(it->second.reported, m->header.stamp.toSec());
    if (it->second.reported > 0.0) it->second.active = true;
    if (it->second.stalled_at >= 0.0 && it->second.reported > it->second.stalled_at) {
      it->second.stalled_at = -1.0;  // moving again: waited for again
      it->second.caught_up = std::chrono::steady_clock::now();
    }
  }

  // Before the first step: every node named in ~wait_for has reported (is up), and every stream a consumer reported
  // on has its subscribers connected; or first_wait passed. A stream's first messages would be lost otherwise.
  void waitForConsumers() {
    const bool consumers = options_.pace && !options_.wait_for.empty();
    if (!consumers && options_.wait_for_subscribers.empty()) return;
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.first_wait);
    std::vector<std::string> missing;
    while (running_ && ros::ok()) {
      missing.clear();
      {
        std::lock_guard<std::mutex> l(pace_mutex_);
        for (const auto& t : options_.wait_for_subscribers)
          if (writer_->subscribers(t) == 0) missing.push_back("a subscriber of " + t);
        for (const auto& n : consumers ? options_.wait_for : std::vector<std::string>()) {
          bool seen = false;
          for (const auto& kv : consumers_) seen |= kv.first.first == n;
          if (!seen) missing.push_back(n);
        }
        for (const auto& kv : consumers_)
          if (!kv.second.sim_topic.empty() && writer_->subscribers(kv.second.sim_topic) == 0)
            missing.push_back("a subscriber of " + kv.second.sim_topic);
      }
      if (missing.empty() || std::chrono::steady_clock::now() > until) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    // Connected now (a publisher counts a subscriber once its connection is up; half a second more for the others
    // of the same topic): from the first step on, every registered consumer is waited for.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    {
      std::lock_guard<std::mutex> l(pace_mutex_);
      for (auto& kv : consumers_) kv.second.active = !kv.second.sim_topic.empty();
    }
    if (!missing.empty()) {
      std::string list;
      for (const auto& n : missing) list += (list.empty() ? "" : ", ") + n;
      NODELET_WARN("rescue_sim: starting without %s (not there within %.0f s)", list.c_str(), options_.first_wait);
    }
  }

  // After a step: wait while a consumer lags further behind what it was sent than its lead. A consumer that holds
  // the simulator for pace_timeout wall seconds (gone, or stuck) is no longer waited for.
  void paceWait() {
    const auto t0 = std::chrono::steady_clock::now();
    bool waited = false;
    while (running_ && ros::ok()) {
      bool lagging = false;
      const auto now = std::chrono::steady_clock::now();
      {
        std::lock_guard<std::mutex> l(pace_mutex_);
        for (auto& kv : consumers_) {
          Consumer& c = kv.second;
          // Not before its first message (a stream's first messages can be lost while its subscriber connects),
          // nor while it is stalled.
          if (c.sim_topic.empty() || !c.active || c.stalled_at >= 0.0) {
            c.caught_up = now;
            continue;
          }
          const auto sent = writer_->sent(c.sim_topic);
          const double lead = c.max_lead < 0.0 ? options_.pace_max_lead : c.max_lead;
          // Nothing processed yet: behind by all that was sent.
          const double done = c.reported > 0.0 ? c.reported : sent.first - 1e-6;
          if (sent.second <= 0.0 || sent.second - done <= lead + 1e-9) {
            c.caught_up = now;
            continue;
          }
          if (now - c.caught_up > std::chrono::duration<double>(options_.pace_timeout)) {
            c.stalled_at = c.reported;
            ++pace_dropped_;
            NODELET_WARN(
                "rescue_sim: %s has not processed %s past %.2f s (sent %.2f s) for %.1f s; not waiting for it "
                "until it moves on",
                kv.first.first.c_str(), kv.first.second.c_str(), c.reported - sim_->scenario().start_time,
                sent.second - sim_->scenario().start_time, options_.pace_timeout);
            continue;
          }
          lagging = true;
        }
      }
      if (!lagging) break;
      waited = true;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (waited) {
      ++pace_waits_;
      pace_wait_s_ = pace_wait_s_.load() + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    s.summary(diagnostic_msgs::DiagnosticStatus::OK, finished_ ? "finished" : "running");
    s.add("sim time (s)", sim_elapsed_.load());
    s.add("real-time factor", achieved_factor_.load());
    s.add("agents", sim_->agentCount());
    if (options_.pace) {
      std::lock_guard<std::mutex> l(pace_mutex_);
      size_t paced = 0;
      for (const auto& kv : consumers_) paced += kv.second.stalled_at < 0.0 && !kv.second.sim_topic.empty();
      s.add("paced consumers", paced);
      s.add("stalls (a consumer not waited for until it moved on)", pace_dropped_);
      s.add("steps that waited for a consumer", pace_waits_.load());
      s.add("wall time waiting for consumers (s)", pace_wait_s_.load());
      if (pace_dropped_ > 0) s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "a consumer stopped keeping up");
    }
  }

  SimulatorNodeOptions options_;
  std::mutex pace_mutex_;
  std::map<std::pair<std::string, std::string>, Consumer> consumers_;  // (node, input topic)
  unsigned long pace_dropped_ = 0;
  std::atomic<unsigned long> pace_waits_{0};
  std::atomic<double> pace_wait_s_{0.0};
  ros::Subscriber pace_sub_;
  std::unique_ptr<OccupancyMap> map_;
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<PublisherWriter> writer_;
  std::unique_ptr<BridgeSink<PublisherWriter>> sink_;
  std::mutex sim_mutex_;
  // Commands and service calls waiting for sim_mutex_. A simulation that cannot keep up with its real-time factor
  // steps back to back, and std::mutex is not fair: without this the loop would take the lock again at once and
  // starve the callbacks (tag reads and writes then fail as the agent drives past).
  std::atomic<int> callers_waiting_{0};
  struct CallerLock {
    explicit CallerLock(SimulatorNodelet& n) : n_(n) {
      ++n_.callers_waiting_;
      n_.sim_mutex_.lock();
      --n_.callers_waiting_;
    }
    ~CallerLock() { n_.sim_mutex_.unlock(); }
    SimulatorNodelet& n_;
  };
  std::thread thread_;
  std::atomic<bool> running_{false}, finished_{false};
  std::atomic<double> sim_elapsed_{0.0}, achieved_factor_{0.0};
  bool markers_dirty_ = false;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  ros::Publisher map_pub_, markers_pub_;
  std::vector<ros::Subscriber> subs_;
  std::vector<ros::ServiceServer> services_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer diag_timer_;
};

}  // namespace rescue_sim

PLUGINLIB_EXPORT_CLASS(rescue_sim::SimulatorNodelet, nodelet::Nodelet)
