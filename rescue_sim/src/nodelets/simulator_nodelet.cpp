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
#include <rescue_msgs/ReadTag.h>
#include <rescue_msgs/WriteTag.h>

#include "rescue_sim/ros_bridge.h"

namespace rescue_sim {

struct SimulatorNodeOptions {
  std::string scenario;                 // path of the scenario YAML (required)
  double realtime_factor = 0.0;         // sim seconds per wall second; 0 = as fast as possible
  bool publish_images = true;           // colour and thermal camera images
  bool publish_side_images = true;      // the Lurker's side camera (its visual odometry needs it)
  bool publish_truth_tf = true;         // tf map -> sim/<agent> (ground truth)
  bool publish_start_transforms = true; // static map -> <agent>/odom at the start pose (known-start assumption)
  bool shutdown_when_finished = false;  // end the process when the scenario's duration is reached
  double start_delay = 1.0;             // wall s to wait after advertising, so that subscribers can connect
  double markers_period = 1.0;          // sim s between /sim/markers messages
  int seed = -1;                        // override the scenario's seed if >= 0
  double duration = -1.0;               // override the scenario's duration (s) if > 0
  std::vector<std::string> truth_odom_agents;  // agents whose odom -> base_link comes from ground truth (no tracker yet)
  std::vector<std::string> device_agents;      // agents whose devices are emulated: their device topics, cmd_vel,
                                               // lurker_cmd and tag services under /<agent>/device/
};

class PublisherWriter {
 public:
  explicit PublisherWriter(ros::NodeHandle nh) : nh_(nh) {}
  template <class M>
  void advertise(const std::string& topic, bool latch = false) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!pubs_.count(topic)) pubs_[topic] = nh_.advertise<M>(topic, 200, latch);
  }
  template <class M>
  void write(const std::string& topic, const M& msg, const ros::Time&) {
    ros::Publisher* p;
    {
      std::lock_guard<std::mutex> l(mutex_);
      auto it = pubs_.find(topic);
      if (it == pubs_.end()) it = pubs_.emplace(topic, nh_.advertise<M>(topic, 200)).first;
      p = &it->second;
    }
    p->publish(msg);
  }

 private:
  ros::NodeHandle nh_;
  std::mutex mutex_;
  std::map<std::string, ros::Publisher> pubs_;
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
    SimulatorNodeOptions& o = options_;
    pnh.param("scenario", o.scenario, o.scenario);
    pnh.param("realtime_factor", o.realtime_factor, o.realtime_factor);
    pnh.param("publish_images", o.publish_images, o.publish_images);
    pnh.param("publish_side_images", o.publish_side_images, o.publish_side_images);
    pnh.param("publish_truth_tf", o.publish_truth_tf, o.publish_truth_tf);
    pnh.param("publish_start_transforms", o.publish_start_transforms, o.publish_start_transforms);
    pnh.param("shutdown_when_finished", o.shutdown_when_finished, o.shutdown_when_finished);
    pnh.param("start_delay", o.start_delay, o.start_delay);
    pnh.param("markers_period", o.markers_period, o.markers_period);
    pnh.param("seed", o.seed, o.seed);
    pnh.param("duration", o.duration, o.duration);
    pnh.param("truth_odom_agents", o.truth_odom_agents, o.truth_odom_agents);
    pnh.param("device_agents", o.device_agents, o.device_agents);
    if (o.scenario.empty()) {
      NODELET_FATAL("rescue_sim: parameter ~scenario (path of a scenario YAML) is required");
      return;
    }
    try {
      Scenario sc = loadScenario(o.scenario);
      if (o.seed >= 0) sc.seed = static_cast<uint64_t>(o.seed);
      if (o.duration > 0) sc.duration = o.duration;
      map_.reset(new OccupancyMap(OccupancyMap::loadYaml(sc.map_yaml)));
      sim_.reset(new Simulator(sc, *map_));
    } catch (const std::exception& e) {
      NODELET_FATAL("rescue_sim: %s", e.what());
      return;
    }
    writer_.reset(new PublisherWriter(nh));
    sink_.reset(new BridgeSink<PublisherWriter>(*writer_, *sim_, o.publish_images, o.publish_truth_tf,
                                                o.publish_side_images));
    std::set<std::string> truth_odom;
    for (const std::string& a : o.truth_odom_agents) {
      if (sim_->agentIndex(a) < 0) NODELET_WARN("rescue_sim: truth_odom_agents names '%s', which is not in the scenario", a.c_str());
      else truth_odom.insert(a);
    }
    sink_->setTruthOdometry(truth_odom);
    std::set<std::string> device_agents;
    for (const std::string& a : o.device_agents) {
      if (sim_->agentIndex(a) < 0) NODELET_WARN("rescue_sim: device_agents names '%s', which is not in the scenario", a.c_str());
      else if (sim_->agentSpec(sim_->agentIndex(a)).type == AgentSpec::PEDESTRIAN)
        NODELET_WARN("rescue_sim: '%s' is a responder; it has no emulated devices", a.c_str());
      else device_agents.insert(a);
    }
    sink_->setDeviceAgents(device_agents);
    advertiseAll(nh);

    std::vector<geometry_msgs::TransformStamped> statics = sensorMounts(*sim_);
    if (o.publish_start_transforms)
      for (const auto& t : startTransforms(*sim_)) statics.push_back(t);
    static_tf_.sendTransform(statics);
    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("/sim/map", 1, true);
    map_pub_.publish(toMsg(*map_, sim_->time()));
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("/sim/markers", 1, true);
    markers_pub_.publish(worldMarkers(*sim_));

    for (size_t i = 0; i < sim_->agentCount(); ++i) {
      const std::string a = "/" + sim_->agentSpec(i).name;
      // Commands and the tag services of an agent with emulated devices reach the simulator through its emulators.
      const std::string d = sink_->deviceTopic(sim_->agentSpec(i).name, "");
      subs_.push_back(nh.subscribe<geometry_msgs::Twist>(d + "cmd_vel", 10, [this, i](const geometry_msgs::Twist::ConstPtr& m) {
        if (!std::isfinite(m->linear.x) || !std::isfinite(m->angular.z)) {
          NODELET_WARN_THROTTLE(5.0, "rescue_sim: ignored a non-finite cmd_vel");
          return;
        }
        CallerLock l(*this);
        sim_->commandVelocity(i, m->linear.x, m->angular.z);
      }));
      if (sim_->agentSpec(i).type == AgentSpec::LURKER)
        subs_.push_back(nh.subscribe<rescue_msgs::LurkerCommand>(d + "lurker_cmd", 10, [this, i](const rescue_msgs::LurkerCommand::ConstPtr& m) {
          CallerLock l(*this);
          sim_->commandLurker(i, m->left_track, m->right_track, m->front_flipper, m->rear_flipper);
        }));
      subs_.push_back(nh.subscribe<geometry_msgs::PoseStamped>(a + "/goal", 10, [this, i](const geometry_msgs::PoseStamped::ConstPtr& m) {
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
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID("rescue_sim");
    diagnostics_->add("simulator", this, &SimulatorNodelet::diagnose);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    NODELET_INFO("rescue_sim: scenario '%s', %zu agents, %.0f s, %s", sim_->scenario().name.c_str(), sim_->agentCount(),
                 sim_->scenario().duration,
                 o.realtime_factor > 0 ? ("x" + std::to_string(o.realtime_factor) + " real time").c_str() : "as fast as possible");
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
      if (a.type == AgentSpec::ZERG) w.advertise<rescue_msgs::WheelEncoders>(sink_->deviceTopic(a.name, "wheel_encoders"));
      if (a.type != AgentSpec::PEDESTRIAN) {
        w.advertise<rescue_msgs::McuState>(sink_->deviceTopic(a.name, "mcu_state"));
        if (options_.publish_images && sim_->scenario().camera.enabled) {
          w.advertise<sensor_msgs::Image>(p + "camera_color/image_raw");
          w.advertise<sensor_msgs::Image>(p + "camera_thermal/image_raw");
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
          NODELET_INFO("rescue_sim: %3d %% of the scenario (%.0f of %.0f s sim time, %.1f x real time, %zu tags placed)",
                       10 * tenth, sim_->elapsed(), sim_->scenario().duration, achieved_factor_.load(), sim_->tags().size());
        }
      }
      // Let waiting callbacks in before the next step (a few ms at most: the simulation must go on).
      for (int k = 0; k < 50 && callers_waiting_.load() > 0; ++k) std::this_thread::sleep_for(std::chrono::microseconds(100));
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

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    s.summary(diagnostic_msgs::DiagnosticStatus::OK, finished_ ? "finished" : "running");
    s.add("sim time (s)", sim_elapsed_.load());
    s.add("real-time factor", achieved_factor_.load());
    s.add("agents", sim_->agentCount());
  }

  SimulatorNodeOptions options_;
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
