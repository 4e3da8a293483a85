// Teleoperation (rescue_drivers/joystick.h): sensor_msgs/Joy on "joy" to geometry_msgs/Twist on "cmd_vel" and, for
// the Lurker (~lurker: true), rescue_msgs/LurkerCommand on "lurker_cmd" (track relays and flippers). Nothing is
// sent unless the dead-man button is held; on its release, and when no Joy has come for ~joy_timeout, one stop
// command is sent and then nothing, so that autonomy can take over.
#include <memory>
#include <mutex>

#include <geometry_msgs/Twist.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Joy.h>

#include <rescue_msgs/LurkerCommand.h>

#include "rescue_common/ros_parameters.h"
#include "rescue_drivers/joystick.h"
#include "rescue_drivers/node_options.h"

namespace rescue_drivers {

class TeleopNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const TeleopNodeOptions o = rescue_common::loadParameters(pnh, teleopParameters());
    options_ = o.teleop;
    lurker_ = o.lurker;
    joy_timeout_ = o.joy_timeout;
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 10);
    if (lurker_) lurker_pub_ = nh.advertise<rescue_msgs::LurkerCommand>("lurker_cmd", 10);
    joy_sub_ = nh.subscribe("joy", 10, &TeleopNodelet::onJoy, this);
    timer_ = nh.createWallTimer(ros::WallDuration(0.1), [this](const ros::WallTimerEvent&) { watchdog(); });
  }

 private:
  void send(const joystick::TeleopCommand& c) {
    geometry_msgs::Twist t;
    t.linear.x = c.linear;
    t.angular.z = c.angular;
    cmd_pub_.publish(t);
    if (lurker_) {
      rescue_msgs::LurkerCommand l;
      l.header.stamp = ros::Time::now();
      l.left_track = static_cast<int8_t>(c.left_track);
      l.right_track = static_cast<int8_t>(c.right_track);
      l.front_flipper = static_cast<int8_t>(c.front_flipper);
      l.rear_flipper = static_cast<int8_t>(c.rear_flipper);
      lurker_pub_.publish(l);
    }
  }

  void onJoy(const sensor_msgs::Joy::ConstPtr& j) {
    std::lock_guard<std::mutex> l(mutex_);
    joystick::State s;
    s.axes = j->axes;
    s.buttons = j->buttons;
    const auto c = joystick::teleop(s, options_);
    last_joy_ = ros::WallTime::now();
    if (c.active) {
      send(c);
      driving_ = true;
    } else if (driving_) {
      send(joystick::TeleopCommand());  // released: one stop
      driving_ = false;
    }
  }

  void watchdog() {
    std::lock_guard<std::mutex> l(mutex_);
    if (driving_ && (ros::WallTime::now() - last_joy_).toSec() > joy_timeout_) {
      NODELET_WARN("teleop: no joypad input for %.1f s; stopping", joy_timeout_);
      send(joystick::TeleopCommand());
      driving_ = false;
    }
  }

  joystick::TeleopOptions options_;
  bool lurker_ = false, driving_ = false;
  double joy_timeout_ = 0.5;
  ros::WallTime last_joy_;
  std::mutex mutex_;
  ros::Publisher cmd_pub_, lurker_pub_;
  ros::Subscriber joy_sub_;
  ros::WallTimer timer_;
};

}  // namespace rescue_drivers

PLUGINLIB_EXPORT_CLASS(rescue_drivers::TeleopNodelet, nodelet::Nodelet)
