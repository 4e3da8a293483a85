// A joypad that is not there: a named pipe at ~path that delivers Linux joystick records (js_event) as
// /dev/input/js* does: the initial state of ~axes axes and ~buttons buttons (0x80 bit) when the pipe is created,
// then one record per change of the sensor_msgs/Joy it is fed on "joy_in". Faults on "~fault": "unplug S" (the
// pipe disappears for S seconds, as a pulled USB pad; the driver sees end of file), "replace" (a new pipe under the
// same name while the old one stays open and silent), "garbage N" (N records of an unknown type).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

#include <ros/ros.h>
#include <sensor_msgs/Joy.h>
#include <std_msgs/String.h>

#include "rescue_drivers/joystick.h"

using namespace rescue_drivers;

class JoystickEmulator {
 public:
  JoystickEmulator(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    pnh.param("path", path_, path_);
    pnh.param("axes", axes_, axes_);
    pnh.param("buttons", buttons_, buttons_);
    plug();
    joy_sub_ = nh.subscribe("joy_in", 20, &JoystickEmulator::onJoy, this);
    fault_sub_ = pnh.subscribe("fault", 10, &JoystickEmulator::onFault, this);
    timer_ = nh.createWallTimer(ros::WallDuration(0.05), [this](const ros::WallTimerEvent&) {
      if (fd_ < 0 && !replug_at_.isZero() && ros::WallTime::now() >= replug_at_) {
        plug();
        replug_at_ = ros::WallTime();
      }
    });
  }
  ~JoystickEmulator() {
    unplug();
    if (stale_fd_ >= 0) ::close(stale_fd_);
  }

 private:
  void plug() {
    ::unlink(path_.c_str());
    if (::mkfifo(path_.c_str(), 0666) != 0)
      ROS_FATAL("joystick_emulator: mkfifo %s: %s", path_.c_str(), std::strerror(errno));
    fd_ = ::open(path_.c_str(), O_RDWR | O_NONBLOCK);  // read-write: never blocks, and the pipe stays open
    last_ = sensor_msgs::Joy();
    last_.axes.assign(axes_, 0.0f);
    last_.buttons.assign(buttons_, 0);
    for (int i = 0; i < axes_; ++i)
      write(joystick::Event{0, 0, joystick::kAxis | joystick::kInit, static_cast<uint8_t>(i)});
    for (int i = 0; i < buttons_; ++i)
      write(joystick::Event{0, 0, joystick::kButton | joystick::kInit, static_cast<uint8_t>(i)});
    ROS_INFO("joystick_emulator: pad on %s", path_.c_str());
  }

  void unplug() {
    // The name goes first: a driver that sees end of file and reopens at once must find no pipe, not the old one
    // (an orphaned pipe that never gets a writer again; a pulled pad's /dev/input/js* also vanishes at once).
    ::unlink(path_.c_str());
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  void write(const joystick::Event& e) {
    if (fd_ < 0) return;
    uint8_t b[joystick::kEventBytes];
    joystick::encode(e, b);
    if (::write(fd_, b, sizeof b) != static_cast<ssize_t>(sizeof b))
      ROS_WARN_THROTTLE(5.0, "joystick_emulator: pipe full");
  }

  void onFault(const std_msgs::String::ConstPtr& m) {
    std::istringstream in(m->data);
    std::string what;
    double v = 1;
    in >> what >> v;
    if (what == "unplug") {
      unplug();
      replug_at_ = ros::WallTime::now() + ros::WallDuration(v);
    } else if (what == "replace") {
      // A new pad under the same name while the old node stays open without an error: the old pipe keeps its
      // writer (so its reader sees no end of file) and gets nothing more.
      if (stale_fd_ >= 0) ::close(stale_fd_);
      stale_fd_ = fd_;
      fd_ = -1;
      plug();
    } else if (what == "garbage") {
      for (int i = 0; i < static_cast<int>(v); ++i) write(joystick::Event{0, 123, 0x04, 1});
    } else {
      ROS_WARN("joystick_emulator: unknown fault '%s'", m->data.c_str());
      return;
    }
    ROS_INFO("joystick_emulator: fault %s", m->data.c_str());
  }

  void onJoy(const sensor_msgs::Joy::ConstPtr& j) {
    const uint32_t t = static_cast<uint32_t>(ros::WallTime::now().toNSec() / 1000000ULL);
    for (size_t i = 0; i < j->axes.size() && i < static_cast<size_t>(axes_); ++i)
      if (j->axes[i] != last_.axes[i])
        write(joystick::Event{t, static_cast<int16_t>(std::lround(std::max(-1.0f, std::min(1.0f, j->axes[i])) * 32767)),
                              joystick::kAxis, static_cast<uint8_t>(i)});
    for (size_t i = 0; i < j->buttons.size() && i < static_cast<size_t>(buttons_); ++i)
      if (j->buttons[i] != last_.buttons[i])
        write(joystick::Event{t, static_cast<int16_t>(j->buttons[i] != 0), joystick::kButton, static_cast<uint8_t>(i)});
    for (size_t i = 0; i < last_.axes.size() && i < j->axes.size(); ++i) last_.axes[i] = j->axes[i];
    for (size_t i = 0; i < last_.buttons.size() && i < j->buttons.size(); ++i) last_.buttons[i] = j->buttons[i];
  }

  std::string path_ = "/tmp/joystick_emulator";
  int axes_ = 6, buttons_ = 12, fd_ = -1, stale_fd_ = -1;
  sensor_msgs::Joy last_;
  ros::WallTime replug_at_;
  ros::Subscriber joy_sub_, fault_sub_;
  ros::WallTimer timer_;
};

int main(int argc, char** argv) {
  ros::init(argc, argv, "joystick_emulator");
  ros::NodeHandle nh, pnh("~");
  JoystickEmulator e(nh, pnh);
  ros::spin();
  return 0;
}
