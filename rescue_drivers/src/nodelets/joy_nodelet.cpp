// Joypad driver (Linux joystick API, /dev/input/js*; rescue_drivers/joystick.h): sensor_msgs/Joy on "joy" at every
// change and at ~autorepeat_rate while nothing changes (so a held stick keeps its command alive downstream). A pad
// that is unplugged (ENODEV, end of file) is reopened with back-off; diagnostics say which device and how often.
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <memory>
#include <mutex>
#include <poll.h>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Joy.h>

#include "rescue_common/ros_parameters.h"
#include "rescue_drivers/backoff.h"
#include "rescue_drivers/joystick.h"
#include "rescue_drivers/node_options.h"

namespace rescue_drivers {

class JoyNodelet : public nodelet::Nodelet {
 public:
  ~JoyNodelet() override {
    running_ = false;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) ::close(fd_);
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const JoyNodeOptions o = rescue_common::loadParameters(pnh, joyParameters());
    device_ = o.device;
    autorepeat_rate_ = o.autorepeat_rate;
    backoff_.set(o.reconnect_min, o.reconnect_max);
    frame_ = o.frame_id;
    pub_ = nh.advertise<sensor_msgs::Joy>("joy", 20);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID("joypad " + device_);
    diagnostics_->add("device", this, &JoyNodelet::diagnose);
    diag_timer_ =
        nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    running_ = true;
    thread_ = std::thread(&JoyNodelet::run, this);
  }

 private:
  void publish() {
    sensor_msgs::JoyPtr m(new sensor_msgs::Joy);
    m->header.stamp = ros::Time::now();
    m->header.frame_id = frame_;
    m->axes = state_.axes;
    m->buttons = state_.buttons;
    pub_.publish(m);
    last_pub_ = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> l(mutex_);
    ++published_;
  }

  void run() {
    uint8_t buf[joystick::kEventBytes * 64];
    size_t have = 0;
    while (running_ && ros::ok()) {
      if (fd_ < 0) {
        fd_ = ::open(device_.c_str(), O_RDONLY | O_NONBLOCK);
        if (fd_ < 0) {
          {
            std::lock_guard<std::mutex> l(mutex_);
            last_error_ = device_ + ": " + std::strerror(errno);
          }
          NODELET_WARN_THROTTLE(10.0, "joy: %s; retrying in %.1f s", last_error_.c_str(), backoff_.delay());
          backoff_.wait([this] { return running_.load(); });
          continue;
        }
        backoff_.reset();
        have = 0;
        state_ = joystick::State();
        std::lock_guard<std::mutex> l(mutex_);
        ++connects_;
        NODELET_INFO("joy: reading %s", device_.c_str());
      }
      pollfd p{fd_, POLLIN, 0};
      const int r = ::poll(&p, 1, 20);
      if (r > 0 && (p.revents & POLLIN)) {
        const ssize_t n = ::read(fd_, buf + have, sizeof buf - have);
        if (n > 0) {
          have += n;
          size_t used = 0;
          for (; used + joystick::kEventBytes <= have; used += joystick::kEventBytes)
            if (!joystick::apply(joystick::decode(buf + used), &state_)) {
              std::lock_guard<std::mutex> l(mutex_);
              ++ignored_;
            }
          std::memmove(buf, buf + used, have - used);
          have -= used;
        } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
          lost(n == 0 ? "end of file" : std::strerror(errno));
          continue;
        }
      } else if (r > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL))) {
        lost("device hung up");
        continue;
      }
      if (std::chrono::steady_clock::now() - last_check_ > std::chrono::seconds(1)) {
        last_check_ = std::chrono::steady_clock::now();
        if (!stillThere()) {
          lost("device name gone or replaced");
          continue;
        }
      }
      const bool repeat = autorepeat_rate_ > 0 && std::chrono::steady_clock::now() - last_pub_ >
                                                      std::chrono::duration<double>(1.0 / autorepeat_rate_);
      if (state_.changed || (repeat && (!state_.axes.empty() || !state_.buttons.empty()))) {
        state_.changed = false;
        publish();
      }
    }
  }

  // Whether the device name still refers to the file that is open: a pad unplugged and plugged again can come back
  // as a new node under the same name while the old descriptor hangs without an error (seen with named pipes).
  bool stillThere() const {
    struct stat named, open;
    if (::stat(device_.c_str(), &named) != 0 || ::fstat(fd_, &open) != 0) return false;
    return named.st_dev == open.st_dev && named.st_ino == open.st_ino && named.st_rdev == open.st_rdev;
  }

  void lost(const std::string& why) {
    NODELET_WARN("joy: %s: %s; reopening", device_.c_str(), why.c_str());
    ::close(fd_);
    fd_ = -1;
    // The pad's state is unknown now: a last message with everything released, so that nothing keeps driving.
    for (auto& b : state_.buttons) b = 0;
    for (auto& a : state_.axes) a = 0.0f;
    publish();
    std::lock_guard<std::mutex> l(mutex_);
    last_error_ = why;
    ++disconnects_;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> l(mutex_);
    if (fd_ < 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no joypad: " + last_error_);
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "reading");
    s.add("device", device_);
    s.add("messages published", published_);
    s.add("events ignored", ignored_);
    s.add("connections", connects_);
    s.add("connections lost", disconnects_);
    s.add("last error", last_error_);
  }

  std::string device_ = "/dev/input/js0", frame_ = "joy", last_error_;
  double autorepeat_rate_ = 20.0;
  Backoff backoff_;
  std::atomic<int> fd_{-1};
  joystick::State state_;
  std::chrono::steady_clock::time_point last_pub_, last_check_;
  std::atomic<bool> running_{false};
  unsigned long published_ = 0, ignored_ = 0, connects_ = 0, disconnects_ = 0;
  std::mutex mutex_;
  std::thread thread_;
  ros::Publisher pub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer diag_timer_;
};

}  // namespace rescue_drivers

PLUGINLIB_EXPORT_CLASS(rescue_drivers::JoyNodelet, nodelet::Nodelet)
