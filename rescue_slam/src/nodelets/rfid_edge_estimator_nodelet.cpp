// Thin ROS wrapper of RfidEdgeEstimator (every agent, SPEC 3.6): pose-tracking increments on "displacement" and tag
// reads on "rfid/detections" in; one rescue_msgs/RfidEdge per new tag on "rfid/edges" out. The agent's start is the
// first "tag" (start/<agent>), so the station can anchor the first edge at the agent's known entry pose.
#include <cmath>
#include <memory>
#include <mutex>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include <rescue_msgs/Displacement2D.h>
#include <rescue_msgs/RfidDetection.h>
#include <rescue_msgs/RfidEdge.h>

#include "rescue_slam/dead_reckoning.h"
#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_pace.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_slam/node_options.h"
#include "rescue_slam/rfid_slam.h"

namespace rescue_slam {

using rescue_common::tfPrefix;

class RfidEdgeEstimatorNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const RfidEdgeEstimatorNodeOptions o = rescue_common::loadParameters(pnh, rfidEdgeEstimatorParameters());
    noise_ = o.noise;
    estimator_.reset(new TimeAlignedEdgeEstimator(o.estimator));
    agent_ = tfPrefix(pnh, nh.getNamespace());
    // Every subscriber gets the agent's whole chain when it connects (not only what follows): a team-link bridge
    // restarted after a crash, or a station started late, would otherwise miss the edges of the meantime, and a
    // chain with a gap cannot be placed. Receivers drop edges they hold (agent, tag, time).
    ros::AdvertiseOptions ao = ros::AdvertiseOptions::create<rescue_msgs::RfidEdge>(
        "rfid/edges", 50, [this](const ros::SingleSubscriberPublisher& p) { replay(p); },
        ros::SubscriberStatusCallback(), ros::VoidConstPtr(), nullptr);
    pub_ = nh.advertise(ao);
    disp_sub_ = nh.subscribe("displacement", 1000, &RfidEdgeEstimatorNodelet::onDisplacement, this);
    det_sub_ = nh.subscribe("rfid/detections", 100, &RfidEdgeEstimatorNodelet::onDetection, this);
    pace_.init(nh, getName(), det_sub_, 0.0);  // lock-step: each read's edge goes out before the simulator moves on
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(agent_.empty() ? "rfid_edge_estimator" : agent_);
    diagnostics_->add("rfid edge estimator", this, &RfidEdgeEstimatorNodelet::diagnose);
    timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    // Reads of an agent that stands (no increment to place them in) go out after max_read_wait.
    flush_timer_ = nh.createTimer(ros::Duration(0.25), [this](const ros::TimerEvent&) {
      std::lock_guard<std::mutex> l(mutex_);
      publish(estimator_->flush(ros::Time::now().toSec()));
    });
  }

 private:
  void onDisplacement(const rescue_msgs::Displacement2D::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!std::isfinite(m->d) || !std::isfinite(m->alpha)) {
      ++dropped_;
      return;
    }
    start(m->header.stamp.toSec());
    Eigen::Matrix2d cov = Eigen::Map<const Eigen::Matrix<double, 2, 2, Eigen::RowMajor>>(m->covariance.data());
    if (!cov.allFinite() || cov.cwiseAbs().sum() == 0.0)
      cov = motionCovariance(m->d, m->absolute_heading ? 0.0 : m->alpha, noise_);
    publish(estimator_->increment(m->header.stamp.toSec(), m->d, m->alpha, cov, m->absolute_heading));
  }

  void onDetection(const rescue_msgs::RfidDetection::ConstPtr& m) {
    handleDetection(m);
    pace_.processed(m->header.stamp);
  }

  void handleDetection(const rescue_msgs::RfidDetection::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    if (m->uid.empty()) return;
    // A tag read before the first increment (one dropped at the start) still joins the chain, at the start pose.
    start(m->header.stamp.toSec());
    ++detections_;
    publish(estimator_->detection(m->uid, m->header.stamp.toSec()));
  }

  void publish(const std::vector<RfidEdgeEstimate>& edges) {
    for (const RfidEdgeEstimate& e : edges) {
      rescue_msgs::RfidEdgePtr out(new rescue_msgs::RfidEdge);
      out->agent = agent_;
      out->from_uid = e.from_uid;
      out->to_uid = e.to_uid;
      out->displacement.x = e.displacement.x();
      out->displacement.y = e.displacement.y();
      out->displacement.theta = e.displacement.z();
      for (int i = 0; i < 9; ++i) out->covariance[i] = e.covariance(i / 3, i % 3);
      out->t_from = ros::Time(e.t_from);
      out->t_to = ros::Time(e.t_to);
      out->kind = rescue_msgs::RfidEdge::ODOMETRY;
      pub_.publish(out);
      if (history_.size() < kHistoryMax) history_.push_back(out);
      ++edges_;
    }
  }

  // A new subscriber: the chain so far, to it alone.
  void replay(const ros::SingleSubscriberPublisher& p) {
    std::lock_guard<std::mutex> l(mutex_);
    for (const auto& e : history_) p.publish(*e);
    replays_ += history_.empty() ? 0 : 1;
  }

  // The start pose is the first node of the agent's chain.
  void start(double t) {
    if (started_) return;
    estimator_->start("start/" + agent_, t);
    started_ = true;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!started_)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no pose-tracking increments yet");
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "integrating since " + estimator_->estimator().currentTag());
    s.add("edges published", edges_);
    s.add("chains replayed to new subscribers", replays_);
    s.add("tag reads", detections_);
    s.add("reads waiting for their increment", estimator_->waiting());
    s.add("reads taken late (older than the last increment)", estimator_->lateReads());
    s.add("dropped increments", dropped_);
  }

  std::unique_ptr<TimeAlignedEdgeEstimator> estimator_;
  MotionNoiseOptions noise_;
  std::string agent_;
  bool started_ = false;
  std::mutex mutex_;
  unsigned long edges_ = 0, detections_ = 0, dropped_ = 0, replays_ = 0;
  static constexpr size_t kHistoryMax = 100000;         // edges kept for new subscribers (hours of a mission)
  std::vector<rescue_msgs::RfidEdgeConstPtr> history_;  // every edge published, in order
  ros::Publisher pub_;
  ros::Subscriber disp_sub_, det_sub_;
  rescue_common::PaceReporter pace_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer timer_;
  ros::Timer flush_timer_;
};

}  // namespace rescue_slam

PLUGINLIB_EXPORT_CLASS(rescue_slam::RfidEdgeEstimatorNodelet, nodelet::Nodelet)
