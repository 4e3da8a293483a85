// An RFID reader that is not there: a pseudo-terminal linked at ~link speaking the reader framing of
// rescue_drivers/iso15693.h (rescue_drivers::iso15693::ReaderDevice). The tags in its antenna field: ~tags (UIDs
// always in reach, e.g. for tests) plus "tags_in_field" (std_msgs/String, space-separated UIDs, replacing the
// dynamic part), and a tag seen on "detections_in" (rescue_msgs/RfidDetection, e.g. rescue_sim's) stays in reach for
// ~reach_hold seconds of ROS time (the simulator's clock under it, whatever its speed against the wall). Tag memory is
// the emulator's own (zeros at first), or with ~memory_service (e.g. "device/rfid", rescue_sim's per-agent tag
// services) the simulated tags' memory, fetched at the first READ of a visit (a tag unread for ~refetch_after seconds)
// and written through after every WRITE, so that agents share their tags as in the real world. Faults on "~fault"
// (std_msgs/String): as the Hokuyo emulator's (rescue_drivers/emulated_faults.h).
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <ros/ros.h>
#include <std_msgs/String.h>

#include <rescue_msgs/ReadTag.h>
#include <rescue_msgs/RfidDetection.h>
#include <rescue_msgs/WriteTag.h>

#include "rescue_drivers/emulated_faults.h"
#include "rescue_drivers/iso15693.h"
#include "rescue_drivers/serial_port.h"

using namespace rescue_drivers;
namespace iso = rescue_drivers::iso15693;

class RfidEmulator {
 public:
  RfidEmulator(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    std::string link = "/tmp/rfid_emulator";
    pnh.param("link", link, link);
    pnh.param("reach_hold", reach_hold_, reach_hold_);
    std::string memory_service;
    pnh.param("memory_service", memory_service, memory_service);
    if (!memory_service.empty()) {
      memory_service_ = nh.resolveName(memory_service);
      pnh.param("refetch_after", refetch_after_, refetch_after_);
      connectClients();
    }
    std::vector<std::string> tags;
    pnh.param("tags", tags, tags);
    for (const auto& t : tags) addFixed(t);
    pty_.reset(new PseudoTerminal(link));
    std::string err;
    if (!pty_->plug(&err)) ROS_FATAL("rfid_emulator: %s", err.c_str());
    ROS_INFO("rfid_emulator: reader on %s, %zu tags in reach", link.c_str(), fixed_.size());
    field_sub_ = nh.subscribe("tags_in_field", 10, &RfidEmulator::onField, this);
    det_sub_ = nh.subscribe("detections_in", 50, &RfidEmulator::onDetection, this);
    fault_sub_ = pnh.subscribe("fault", 10, &RfidEmulator::onFault, this);
    timer_ = nh.createWallTimer(ros::WallDuration(0.002), [this](const ros::WallTimerEvent&) { poll(); });
  }

 private:
  void addFixed(const std::string& hex) {
    iso::Uid u;
    if (iso::uidFromHex(hex, &u))
      fixed_.insert(u);
    else
      ROS_WARN("rfid_emulator: '%s' is not a 16-digit UID", hex.c_str());
  }

  void onField(const std_msgs::String::ConstPtr& m) {
    dynamic_.clear();
    std::istringstream in(m->data);
    std::string hex;
    iso::Uid u;
    while (in >> hex)
      if (iso::uidFromHex(hex, &u)) dynamic_[u] = ros::TIME_MAX;  // until replaced
  }

  void onDetection(const rescue_msgs::RfidDetection::ConstPtr& d) {
    iso::Uid u;
    if (iso::uidFromHex(d->uid, &u)) dynamic_[u] = ros::Time::now() + ros::Duration(reach_hold_);
  }

  void onFault(const std_msgs::String::ConstPtr& m) {
    double unplug_for;
    if (!faults_.command(m->data, ros::WallTime::now().toSec(), &unplug_for)) {
      ROS_WARN("rfid_emulator: unknown fault '%s'", m->data.c_str());
      return;
    }
    if (unplug_for > 0) {
      pty_->unplug();
      replug_at_ = ros::WallTime::now() + ros::WallDuration(unplug_for);
    }
    ROS_INFO("rfid_emulator: fault %s", m->data.c_str());
  }

  void poll() {
    if (!pty_->plugged()) {
      std::string err;
      if (!replug_at_.isZero() && ros::WallTime::now() >= replug_at_ && pty_->plug(&err)) {
        ROS_INFO("rfid_emulator: plugged in again");
        replug_at_ = ros::WallTime();
        parser_.clear();
      }
      return;
    }
    char buf[512];
    const int n = pty_->read(buf, sizeof buf, 0);
    if (n <= 0) return;
    parser_.feed(reinterpret_cast<const uint8_t*>(buf), n);
    iso::Frame cmd;
    while (parser_.next(&cmd)) {
      // The field now: the fixed tags, and the dynamic ones still in reach; memory persists for every tag seen.
      const ros::WallTime now = ros::WallTime::now();
      const ros::Time ros_now = ros::Time::now();
      std::map<iso::Uid, std::vector<uint8_t>> field;
      for (const auto& u : fixed_) field[u] = memory_[u];
      for (const auto& kv : dynamic_)
        if (kv.second > ros_now) field[kv.first] = memory_[kv.first];
      device_.field = field;
      const bool memory_command =
          (cmd.code == iso::READ_BLOCKS || cmd.code == iso::WRITE_BLOCKS) && cmd.data.size() >= 10;
      iso::Uid uid{};
      if (memory_command) std::copy(cmd.data.begin(), cmd.data.begin() + 8, uid.begin());
      if (memory_command && !memory_service_.empty() && device_.field.count(uid) && !fetch(uid, &device_.field[uid]))
        device_.field.erase(uid);  // the simulated tag is out of the simulated reader's range after all
      std::vector<uint8_t> reply = device_.handle(cmd);
      for (auto& kv : device_.field) memory_[kv.first] = kv.second;
      if (memory_command && cmd.code == iso::WRITE_BLOCKS && !memory_service_.empty() && reply.size() > 2 &&
          reply[2] == iso::OK &&
          !store(uid, cmd.data[8] * iso::kBlockSize, std::vector<uint8_t>(cmd.data.begin() + 10, cmd.data.end())))
        reply = iso::frame(iso::RF_ERROR, {}), fetched_at_.erase(uid);  // the copy no longer matches the tag
      if (faults_.silent(now.toSec())) continue;
      pty_->write(faults_.apply(std::string(reply.begin(), reply.end())));
    }
  }

  // Persistent connections to the simulator's services (a lookup per call costs more than the reader's timeout
  // under load); made again when the simulator has gone away.
  void connectClients() {
    ros::NodeHandle nh;
    read_client_ = nh.serviceClient<rescue_msgs::ReadTag>(memory_service_ + "/read", true);
    write_client_ = nh.serviceClient<rescue_msgs::WriteTag>(memory_service_ + "/write", true);
  }
  template <class Srv>
  bool call(ros::ServiceClient& client, Srv& srv) {
    if (!client.isValid()) connectClients();
    return client.call(srv);
  }
  // The simulated tag's memory (the copy from earlier in this visit, if any), or false when the simulator cannot
  // reach the tag.
  bool fetch(const iso::Uid& uid, std::vector<uint8_t>* memory) {
    const ros::Time now = ros::Time::now();
    auto it = fetched_at_.find(uid);
    if (it != fetched_at_.end() && now - it->second < ros::Duration(refetch_after_)) {
      it->second = now;
      return true;
    }
    rescue_msgs::ReadTag srv;
    srv.request.uid = iso::uidToHex(uid);
    if (!call(read_client_, srv) || !srv.response.success) return false;
    *memory = srv.response.memory.data;
    memory->resize(device_.blocks_per_tag * iso::kBlockSize, 0);
    fetched_at_[uid] = now;
    return true;
  }
  bool store(const iso::Uid& uid, int offset, const std::vector<uint8_t>& data) {
    rescue_msgs::WriteTag srv;
    srv.request.uid = iso::uidToHex(uid);
    srv.request.offset = static_cast<uint16_t>(offset);
    srv.request.data = data;
    return call(write_client_, srv) && srv.response.success;
  }

  std::unique_ptr<PseudoTerminal> pty_;
  std::string memory_service_;
  ros::ServiceClient read_client_, write_client_;
  iso::StreamParser parser_;
  iso::ReaderDevice device_;
  std::set<iso::Uid> fixed_;
  std::map<iso::Uid, ros::Time> dynamic_;
  std::map<iso::Uid, ros::Time> fetched_at_;
  double refetch_after_ = 1.0;  // s of ROS time: a tag unread for longer is fetched again (a new visit)
  std::map<iso::Uid, std::vector<uint8_t>> memory_;
  double reach_hold_ = 0.3;
  EmulatedFaults faults_;
  ros::WallTime replug_at_;
  ros::Subscriber field_sub_, det_sub_, fault_sub_;
  ros::WallTimer timer_;
};

int main(int argc, char** argv) {
  ros::init(argc, argv, "rfid_emulator");
  ros::NodeHandle nh, pnh("~");
  RfidEmulator e(nh, pnh);
  ros::spin();
  return 0;
}
