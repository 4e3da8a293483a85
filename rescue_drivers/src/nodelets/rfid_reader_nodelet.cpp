// RFID reader driver (ISO 15693, Tagsys Medio S002 class; session rescue_drivers/iso15693_host.h,
// doc/rfid_protocol.md): polls the antenna field (inventory) and publishes each tag read as rescue_msgs/RfidDetection
// on "rfid/detections" with the agent's pose (tf odom -> base_link at the read); offers the tag memory as services
// "rfid/read" and "rfid/write" (rescue_msgs/ReadTag, WriteTag; used by DRFID-SLAM). One worker thread owns the port;
// a reply with a bad CRC is dropped and the command retried; a reader that stops answering or is unplugged is
// reopened with back-off; the services answer "reader not connected" meanwhile.
#include <limits>
#include <memory>

#include <pluginlib/class_list_macros.hpp>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <rescue_msgs/ReadTag.h>
#include <rescue_msgs/RfidDetection.h>
#include <rescue_msgs/WriteTag.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_drivers/iso15693_host.h"
#include "rescue_drivers/node_options.h"
#include "serial_driver.h"

namespace rescue_drivers {

class RfidReaderNodelet : public SerialDriverNodelet {
 public:
  ~RfidReaderNodelet() override { stopDevice(); }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const RfidReaderNodeOptions o = rescue_common::loadParameters(pnh, rfidReaderParameters());
    agent_ = rescue_common::tfPrefix(pnh, nh.getNamespace());
    odom_frame_ = rescue_common::prefixedFrame(agent_, o.odom_frame);
    base_frame_ = rescue_common::prefixedFrame(agent_, o.base_frame);
    tf_buffer_.reset(new tf2_ros::Buffer);
    tf_listener_.reset(new tf2_ros::TransformListener(*tf_buffer_));
    det_pub_ = nh.advertise<rescue_msgs::RfidDetection>("rfid/detections", 50);
    session_.reset(new iso15693::ReaderSession(
        o.reader, [this](const std::vector<iso15693::Uid>& uids, double stamp) { publish(uids, stamp); },
        [] { return ros::Time::now().toSec(); }));
    read_srv_ = nh.advertiseService("rfid/read", &RfidReaderNodelet::onRead, this);
    write_srv_ = nh.advertiseService("rfid/write", &RfidReaderNodelet::onWrite, this);
    setupDiagnostics(
        nh, pnh, "rfid reader " + o.serial.port, "reader",
        [this](diagnostic_updater::DiagnosticStatusWrapper& st, const SerialDeviceStatus& dev) { diagnose(st, dev); });
    startDevice("rfid_reader", o.serial, *session_);
  }

 private:
  void publish(const std::vector<iso15693::Uid>& uids, double stamp) {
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
    if (!have_pose && !uids.empty()) ++reads_without_pose_;
    for (const auto& u : uids) {
      rescue_msgs::RfidDetection d;
      d.header.stamp = ros::Time(stamp);
      d.header.frame_id = odom_frame_;
      d.uid = iso15693::uidToHex(u);
      d.agent = agent_;
      d.pose = pose;
      d.rssi = std::numeric_limits<float>::quiet_NaN();
      det_pub_.publish(d);
    }
  }

  bool onRead(rescue_msgs::ReadTag::Request& req, rescue_msgs::ReadTag::Response& res) {
    res.memory.uid = req.uid;
    res.memory.block_size = iso15693::kBlockSize;
    res.memory.capacity_bytes = static_cast<uint16_t>(session_->options().memory_bytes);
    res.memory.offset = req.offset;
    res.success = session_->readMemory(req.uid, req.offset, req.length, &res.memory.data, &res.message);
    if (res.success) res.memory.header.stamp = ros::Time::now();
    return true;
  }

  bool onWrite(rescue_msgs::WriteTag::Request& req, rescue_msgs::WriteTag::Response& res) {
    res.success = session_->writeMemory(req.uid, req.offset, req.data, &res.message);
    if (res.success) res.written = static_cast<uint16_t>(req.data.size());
    return true;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st, const SerialDeviceStatus& dev) {
    const iso15693::ReaderStats s = session_->stats();
    if (dev.connected) {
      if (s.parser.bad_crc > 0 || s.retried > 0)
        st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "connected; corrupt or missing replies retried");
      else
        st.summary(diagnostic_msgs::DiagnosticStatus::OK, "connected");
    }
    st.add("inventories", s.inventories);
    st.add("tag reads", s.reads);
    st.add("tag reads without a pose", reads_without_pose_.load());
    st.add("memory reads", s.memory_reads);
    st.add("memory writes", s.memory_writes);
    st.add("memory requests failed", s.memory_failures);
    st.add("replies dropped: bad CRC", s.parser.bad_crc);
    st.add("commands retried", s.retried);
    st.add("last device error", s.last_error);
  }

  std::string agent_, odom_frame_, base_frame_;
  std::unique_ptr<iso15693::ReaderSession> session_;
  std::atomic<unsigned long> reads_without_pose_{0};
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher det_pub_;
  ros::ServiceServer read_srv_, write_srv_;
};

}  // namespace rescue_drivers

PLUGINLIB_EXPORT_CLASS(rescue_drivers::RfidReaderNodelet, nodelet::Nodelet)
