// RFID reader driver (ISO 15693, Tagsys Medio S002 class; framing rescue_drivers/iso15693.h, doc/rfid_protocol.md):
// polls the antenna field (inventory) and publishes each tag read as rescue_msgs/RfidDetection on "rfid/detections"
// with the agent's pose (tf odom -> base_link at the read); offers the tag memory as services "rfid/read" and
// "rfid/write" (rescue_msgs/ReadTag, WriteTag; used by DRFID-SLAM), split into commands of at most 32 blocks. One
// worker thread owns the port; a reply with a bad CRC is dropped and the command retried; a reader that stops
// answering or is unplugged is reopened with back-off; services answer "reader not connected" meanwhile.
#include <atomic>
#include <chrono>
#include <limits>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <rescue_msgs/ReadTag.h>
#include <rescue_msgs/RfidDetection.h>
#include <rescue_msgs/WriteTag.h>

#include "rescue_drivers/backoff.h"
#include "rescue_drivers/iso15693.h"
#include "rescue_drivers/serial_port.h"
#include "rescue_common/ros_frames.h"

namespace rescue_drivers {

namespace iso = iso15693;

class RfidReaderNodelet : public nodelet::Nodelet {
 public:
  ~RfidReaderNodelet() override {
    running_ = false;
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param("port", port_, port_);
    pnh.param("baud", baud_, baud_);
    pnh.param("inventory_rate", inventory_rate_, inventory_rate_);
    pnh.param("reply_timeout", reply_timeout_, reply_timeout_);
    pnh.param("retries", retries_, retries_);
    pnh.param("service_timeout", service_timeout_, service_timeout_);
    double backoff_min = 0.5, backoff_max = 8.0;
    pnh.param("reconnect_min", backoff_min, backoff_min);
    pnh.param("reconnect_max", backoff_max, backoff_max);
    backoff_.set(backoff_min, backoff_max);
    pnh.param("memory_bytes", memory_bytes_, memory_bytes_);
    std::string odom = "odom", base = "base_link";
    pnh.param("odom_frame", odom, odom);
    pnh.param("base_frame", base, base);
    agent_ = rescue_common::tfPrefix(pnh, nh.getNamespace());
    odom_frame_ = rescue_common::prefixedFrame(agent_, odom);
    base_frame_ = rescue_common::prefixedFrame(agent_, base);
    tf_buffer_.reset(new tf2_ros::Buffer);
    tf_listener_.reset(new tf2_ros::TransformListener(*tf_buffer_));
    det_pub_ = nh.advertise<rescue_msgs::RfidDetection>("rfid/detections", 50);
    read_srv_ = nh.advertiseService("rfid/read", &RfidReaderNodelet::onRead, this);
    write_srv_ = nh.advertiseService("rfid/write", &RfidReaderNodelet::onWrite, this);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID("rfid reader " + port_);
    diagnostics_->add("reader", this, &RfidReaderNodelet::diagnose);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    running_ = true;
    thread_ = std::thread(&RfidReaderNodelet::run, this);
  }

 private:
  // One command, its reply; retried on silence or a corrupt reply. False if none came.
  bool transact(const std::vector<uint8_t>& request, iso::Frame* reply) {
    for (int attempt = 0; attempt <= retries_; ++attempt) {
      std::string err;
      // A late reply to an earlier (timed-out) request must not be taken for this one's.
      serial_.flushInput();
      parser_.clear();
      if (!serial_.write(std::string(request.begin(), request.end()), &err)) return fail("write: " + err);
      const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(reply_timeout_);
      char buf[1024];
      while (std::chrono::steady_clock::now() < until) {
        const int n = serial_.read(buf, sizeof buf, 20, &err);
        if (n < 0) return fail("device gone: " + err);
        parser_.feed(reinterpret_cast<const uint8_t*>(buf), n);
        if (parser_.next(reply)) return true;
      }
      std::lock_guard<std::mutex> l(mutex_);
      ++retried_;
    }
    return fail("no reply");
  }

  std::string lastError() {
    std::lock_guard<std::mutex> l(mutex_);
    return last_error_;
  }

  bool fail(const std::string& e) {
    std::lock_guard<std::mutex> l(mutex_);
    last_error_ = e;
    return false;
  }

  void run() {
    auto next_inventory = std::chrono::steady_clock::now();
    while (running_ && ros::ok()) {
      if (!connected_) {
        std::string err;
        iso::Frame f;
        std::vector<iso::Uid> uids;
        parser_.clear();
        if (serial_.open(port_, baud_, &err) && transact(iso::inventoryRequest(), &f) && iso::parseInventory(f, &uids, &err)) {
          connected_ = true;
          backoff_.reset();
          std::lock_guard<std::mutex> l(mutex_);
          ++connects_;
          NODELET_INFO("rfid_reader: connected on %s", port_.c_str());
        } else {
          if (!err.empty()) fail(err);
          serial_.close();
          NODELET_WARN_THROTTLE(10.0, "rfid_reader: %s: %s; retrying in %.1f s", port_.c_str(), last_error_.c_str(), backoff_.delay());
          // Requests that were waiting fail now (against the closed port), rather than at their timeout.
          std::deque<std::function<void()>> stale;
          {
            std::lock_guard<std::mutex> l(mutex_);
            stale.swap(jobs_);
          }
          for (auto& j : stale) j();
          std::unique_lock<std::mutex> l(mutex_);
          // On the condition variable rather than Backoff::wait: the destructor wakes it at once.
          cv_.wait_for(l, std::chrono::duration<double>(backoff_.delay()), [this] { return !running_; });
          backoff_.grow();
          continue;
        }
      }
      // Memory jobs first (a DRFID write must not wait behind inventories), then the periodic inventory.
      std::function<void()> job;
      {
        std::unique_lock<std::mutex> l(mutex_);
        cv_.wait_until(l, next_inventory, [this] { return !running_ || !jobs_.empty(); });
        if (!jobs_.empty()) {
          job = jobs_.front();
          jobs_.pop_front();
        }
      }
      if (job) {
        job();
        continue;
      }
      next_inventory = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1.0 / inventory_rate_));
      inventory();
    }
  }

  void lost(const std::string& why) {
    NODELET_WARN("rfid_reader: %s: %s; reconnecting", port_.c_str(), why.c_str());
    serial_.close();
    connected_ = false;
    std::lock_guard<std::mutex> l(mutex_);
    ++disconnects_;
  }

  void inventory() {
    iso::Frame f;
    if (!transact(iso::inventoryRequest(), &f)) return lost(last_error_);
    std::vector<iso::Uid> uids;
    std::string err;
    if (!iso::parseInventory(f, &uids, &err)) {
      fail(err);
      return;
    }
    const ros::Time now = ros::Time::now();
    geometry_msgs::PoseWithCovariance pose;
    pose.pose.orientation.w = 1.0;
    bool have_pose = false;
    try {
      const auto t = tf_buffer_->lookupTransform(odom_frame_, base_frame_, ros::Time(0));
      pose.pose.position.x = t.transform.translation.x;
      pose.pose.position.y = t.transform.translation.y;
      pose.pose.position.z = t.transform.translation.z;
      pose.pose.orientation = t.transform.rotation;
      have_pose = true;
    } catch (const tf2::TransformException&) {
      pose.covariance[0] = -1;  // unknown (REP: a negative variance marks an unset pose)
    }
    for (const auto& u : uids) {
      rescue_msgs::RfidDetection d;
      d.header.stamp = now;
      d.header.frame_id = odom_frame_;
      d.uid = iso::uidToHex(u);
      d.agent = agent_;
      d.pose = pose;
      d.rssi = std::numeric_limits<float>::quiet_NaN();
      det_pub_.publish(d);
    }
    std::lock_guard<std::mutex> l(mutex_);
    reads_ += uids.size();
    ++inventories_;
    if (!have_pose) ++reads_without_pose_;
  }

  // Runs fn on the worker and waits for it; false (with message) if the reader is away or too slow. fn owns copies
  // of what it needs (it may run after a timed-out caller has gone) and leaves its output in *data.
  bool onWorker(const std::function<bool(std::string*, std::vector<uint8_t>*)>& fn,
                std::string* message, std::vector<uint8_t>* data) {
    struct Result {
      bool done = false, ok = false;
      std::string message;
      std::vector<uint8_t> data;
    };
    auto r = std::make_shared<Result>();
    std::unique_lock<std::mutex> l(mutex_);
    if (!connected_) {
      *message = "reader not connected: " + last_error_;
      return false;
    }
    jobs_.push_back([this, fn, r] {
      std::string m;
      std::vector<uint8_t> out;
      const bool ok = fn(&m, &out);
      std::lock_guard<std::mutex> g(mutex_);
      r->ok = ok, r->message = m, r->data = std::move(out), r->done = true;
      cv_.notify_all();
    });
    cv_.notify_all();
    cv_.wait_for(l, std::chrono::duration<double>(service_timeout_), [&] { return r->done; });
    if (!r->done) {
      *message = "reader too slow";
      return false;
    }
    *message = r->message;
    if (data) *data = r->data;
    return r->ok;
  }

  bool onRead(rescue_msgs::ReadTag::Request& req, rescue_msgs::ReadTag::Response& res) {
    iso::Uid uid;
    res.memory.uid = req.uid;
    res.memory.block_size = iso::kBlockSize;
    res.memory.capacity_bytes = static_cast<uint16_t>(memory_bytes_);
    res.memory.offset = req.offset;
    if (!iso::uidFromHex(req.uid, &uid) || req.offset % iso::kBlockSize != 0 || req.offset >= memory_bytes_) {
      res.message = "bad request (UID must be 16 hex digits, offset a multiple of 4 inside the memory)";
      return true;
    }
    const int length = req.length == 0 ? memory_bytes_ - req.offset : std::min<int>(req.length, memory_bytes_ - req.offset);
    std::vector<uint8_t> data;
    const int offset = req.offset;
    res.success = onWorker([this, uid, offset, length](std::string* m, std::vector<uint8_t>* out) {
      for (int at = offset; at < offset + length;) {
        const int blocks = std::min(iso::kMaxBlocksPerCommand, (offset + length - at + iso::kBlockSize - 1) / iso::kBlockSize);
        iso::Frame f;
        std::vector<uint8_t> part;
        if (!transact(iso::readBlocksRequest(uid, at / iso::kBlockSize, blocks), &f)) return (*m = lastError()), false;
        if (!iso::parseReadBlocks(f, blocks, &part, m)) return false;
        out->insert(out->end(), part.begin(), part.end());
        at += blocks * iso::kBlockSize;
      }
      return true;
    }, &res.message, &data);
    if (res.success) {
      data.resize(length);
      res.memory.data = data;
      res.memory.header.stamp = ros::Time::now();
    }
    std::lock_guard<std::mutex> l(mutex_);
    (res.success ? memory_reads_ : memory_failures_)++;
    return true;
  }

  bool onWrite(rescue_msgs::WriteTag::Request& req, rescue_msgs::WriteTag::Response& res) {
    iso::Uid uid;
    if (!iso::uidFromHex(req.uid, &uid) || req.offset % iso::kBlockSize != 0 || req.offset + req.data.size() > static_cast<size_t>(memory_bytes_)) {
      res.message = "bad request (UID, offset or length outside the tag's memory)";
      return true;
    }
    const std::vector<uint8_t> bytes = req.data;
    const int offset = req.offset;
    res.success = onWorker([this, uid, offset, bytes](std::string* m, std::vector<uint8_t>*) {
      for (size_t at = 0; at < bytes.size();) {
        const size_t n = std::min<size_t>(bytes.size() - at, iso::kMaxBlocksPerCommand * iso::kBlockSize);
        iso::Frame f;
        if (!transact(iso::writeBlocksRequest(uid, (offset + at) / iso::kBlockSize,
                                              std::vector<uint8_t>(bytes.begin() + at, bytes.begin() + at + n)), &f))
          return (*m = lastError()), false;
        if (!iso::parseWriteBlocks(f, m)) return false;
        at += n;
      }
      return true;
    }, &res.message, nullptr);
    if (res.success) res.written = static_cast<uint16_t>(bytes.size());
    std::lock_guard<std::mutex> l(mutex_);
    (res.success ? memory_writes_ : memory_failures_)++;
    return true;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> l(mutex_);
    const auto& ps = parser_.stats();
    if (!connected_) s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "not connected: " + last_error_);
    else if (ps.bad_crc > 0 || retried_ > 0) s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "connected; corrupt or missing replies retried");
    else s.summary(diagnostic_msgs::DiagnosticStatus::OK, "connected");
    s.add("port", port_);
    s.add("inventories", inventories_);
    s.add("tag reads", reads_);
    s.add("tag reads without a pose", reads_without_pose_);
    s.add("memory reads", memory_reads_);
    s.add("memory writes", memory_writes_);
    s.add("memory requests failed", memory_failures_);
    s.add("replies dropped: bad CRC", ps.bad_crc);
    s.add("commands retried", retried_);
    s.add("connections", connects_);
    s.add("connections lost", disconnects_);
    s.add("last error", last_error_);
  }

  std::string port_ = "/dev/ttyUSB0", agent_, odom_frame_, base_frame_, last_error_;
  int baud_ = 115200, retries_ = 2, memory_bytes_ = 256;
  double inventory_rate_ = 10.0, reply_timeout_ = 0.2, service_timeout_ = 2.0;
  Backoff backoff_;
  SerialPort serial_;
  iso::StreamParser parser_;
  std::atomic<bool> running_{false}, connected_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  unsigned long inventories_ = 0, reads_ = 0, reads_without_pose_ = 0, memory_reads_ = 0, memory_writes_ = 0,
                memory_failures_ = 0, retried_ = 0, connects_ = 0, disconnects_ = 0;
  std::thread thread_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher det_pub_;
  ros::ServiceServer read_srv_, write_srv_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer diag_timer_;
};

}  // namespace rescue_drivers

PLUGINLIB_EXPORT_CLASS(rescue_drivers::RfidReaderNodelet, nodelet::Nodelet)
