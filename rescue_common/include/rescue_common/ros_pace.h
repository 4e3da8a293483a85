// Reports to a pacing simulator (rescue_sim's ~pace) how far a node has processed one of its inputs, so that the
// simulator never runs ahead of its slowest consumer by more than a lead and no consumer drops or delays data under
// load: the same scenario then gives the same results however loaded the machine is. Publishes
// rescue_msgs/PaceReport on the topic of the global parameter /pace_topic, which only a paced simulation sets
// (sim.launch pace:=true); without it, and while nobody listens, nothing is published (a robot, a bag replay).
// ROS side.
#pragma once

#include <string>

#include <ros/ros.h>

#include <rescue_msgs/PaceReport.h>

namespace rescue_common {

class PaceReporter {
 public:
  // input: the subscriber whose messages are reported; max_lead (s): how far the simulator may run ahead of this
  // input (0: lock-step; negative: the simulator's default).
  void init(ros::NodeHandle& nh, const std::string& node, const ros::Subscriber& input, double max_lead = -1.0) {
    std::string topic;
    if (!ros::param::get("/pace_topic", topic) || topic.empty()) return;  // not in a paced simulation
    pub_ = nh.advertise<rescue_msgs::PaceReport>(topic, 100);
    msg_.node = node;
    msg_.topic = input.getTopic();
    msg_.max_lead = max_lead;
    // Until the first message: "here, nothing processed yet" (stamp 0) twice a second, so that a simulator told to
    // wait for this node before its first step knows it is up.
    hello_ = nh.createWallTimer(ros::WallDuration(0.5), [this](const ros::WallTimerEvent&) {
      if (!last_.isZero()) return hello_.stop();
      if (pub_.getNumSubscribers() == 0) return;
      msg_.header.stamp = ros::Time(0);
      pub_.publish(msg_);
    });
  }
  // A message of the input with this stamp has been processed, its outputs published. Reports at most every
  // min_interval seconds of stamps (always in lock-step).
  void processed(const ros::Time& stamp, double min_interval = 0.02) {
    if (!pub_ || pub_.getNumSubscribers() == 0) return;
    if (msg_.max_lead != 0.0 && !last_.isZero() && (stamp - last_).toSec() < min_interval && stamp >= last_) return;
    last_ = stamp;
    msg_.header.stamp = stamp;
    pub_.publish(msg_);
  }

 private:
  ros::Publisher pub_;
  rescue_msgs::PaceReport msg_;
  ros::Time last_;
  ros::WallTimer hello_;
};

}  // namespace rescue_common
