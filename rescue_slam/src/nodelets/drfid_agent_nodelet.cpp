// DRFID-SLAM on one agent (thesis 4.4, Algorithm 2): on each edge of the agent's edge estimator ("rfid/edges") it
// reads the memory of the tag it has just reached ("rfid/read"), decodes it (a corrupt or foreign image is reported
// and never merged), writes its managed edge and the entries the tag lacks, takes what the tag knew into its own graph,
// and writes the tag back ("rfid/write"). Publishes the agent's union graph (rescue_msgs/RfidGraph on "drfid/graph")
// and the tag image it wrote (rescue_msgs/DrfidTagImage on "drfid/tag_image"). When agents meet in radio range they
// exchange the same entries (union by key) over a shared topic ("/drfid/exchange"), accepted only from agents the
// radio links ("/sim/radio" in the simulator) say are connected. Edges go to the tags north-aligned (map axes, from
// the agent's start pose and its own heading), and after each merge the agent corrects itself locally: the positions
// of all tags it knows, its start fixed ("drfid/corrected_graph", rescue_msgs/RfidGraph with nodes in the map frame).
// Thin glue around rescue_slam/drfid.h.
#include <cmath>
#include <cstdlib>
#include <functional>
#include <set>
#include <map>
#include <memory>
#include <mutex>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcException.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <rescue_msgs/DrfidTagImage.h>
#include <rescue_msgs/RadioLinks.h>
#include <rescue_msgs/ReadTag.h>
#include <rescue_msgs/RfidDetection.h>
#include <rescue_msgs/RfidEdge.h>
#include <rescue_msgs/RfidGraph.h>
#include <rescue_msgs/WriteTag.h>

#include "rescue_slam/drfid.h"
#include "rescue_slam/ros_frames.h"
#include "rescue_slam/scan_matcher.h"  // composePose

namespace rescue_slam {

uint32_t idOf(const std::string& uid) { return drfidKey(uid); }

class DrfidAgentNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param("tag_memory_bytes", memory_bytes_, memory_bytes_);
    pnh.param("give_up_after", give_up_after_, give_up_after_);
    agent_ = tfPrefix(pnh, nh.getNamespace());
    std::vector<double> start{0.0, 0.0, 0.0};
    pnh.param("start_pose", start, start);
    // Or the agent's entry of a team list (a rescue_sim scenario's agents: [{name, start: [x, y, yaw]}, ...]).
    XmlRpc::XmlRpcValue team;
    if (pnh.getParam("agents", team) && team.getType() == XmlRpc::XmlRpcValue::TypeArray) {
      try {
        for (int i = 0; i < team.size(); ++i)
          if (team[i].hasMember("name") && static_cast<std::string>(team[i]["name"]) == agent_ && team[i].hasMember("start")) {
            XmlRpc::XmlRpcValue& v = team[i]["start"];
            start.clear();
            for (int k = 0; k < v.size(); ++k)
              start.push_back(v[k].getType() == XmlRpc::XmlRpcValue::TypeInt ? static_cast<double>(static_cast<int>(v[k]))
                                                                              : static_cast<double>(v[k]));
          }
      } catch (const XmlRpc::XmlRpcException& e) {
        NODELET_ERROR("drfid: ~agents is malformed (%s); using ~start_pose", e.getMessage().c_str());
      }
    }
    if (start.size() != 3 || !std::isfinite(start[0]) || !std::isfinite(start[1]) || !std::isfinite(start[2])) {
      NODELET_ERROR("drfid: start_pose must be [x, y, yaw] (m, m, rad); using [0, 0, 0]");
      start = {0.0, 0.0, 0.0};
    }
    start_ = Eigen::Vector3d(start[0], start[1], start[2]);
    pnh.param("north_aligned", north_aligned_, north_aligned_);
    pnh.param("map_frame", map_frame_, map_frame_);
    own_pose_[idOf("start/" + agent_)] = start_;
    corrected_pub_ = nh.advertise<rescue_msgs::RfidGraph>("drfid/corrected_graph", 2, true);
    read_ = nh.serviceClient<rescue_msgs::ReadTag>("rfid/read");
    write_ = nh.serviceClient<rescue_msgs::WriteTag>("rfid/write");
    graph_pub_ = nh.advertise<rescue_msgs::RfidGraph>("drfid/graph", 2, true);
    image_pub_ = nh.advertise<rescue_msgs::DrfidTagImage>("drfid/tag_image", 10);
    sub_ = nh.subscribe("rfid/edges", 50, &DrfidAgentNodelet::onEdge, this);
    det_sub_ = nh.subscribe("rfid/detections", 50, &DrfidAgentNodelet::onDetection, this);
    pnh.param("radio_exchange", radio_exchange_, radio_exchange_);
    pnh.param("exchange_period", exchange_period_, exchange_period_);
    std::string exchange_topic = "/drfid/exchange", links_topic = "/sim/radio";
    pnh.param("exchange_topic", exchange_topic, exchange_topic);
    pnh.param("radio_links_topic", links_topic, links_topic);
    if (radio_exchange_) {
      exchange_pub_ = nh.advertise<rescue_msgs::RfidGraph>(exchange_topic, 10);
      exchange_sub_ = nh.subscribe(exchange_topic, 20, &DrfidAgentNodelet::onExchange, this);
      links_sub_ = nh.subscribe(links_topic, 5, &DrfidAgentNodelet::onLinks, this);
      exchange_timer_ = nh.createWallTimer(ros::WallDuration(exchange_period_), [this](const ros::WallTimerEvent&) { broadcast(); });
    }
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(agent_.empty() ? "drfid_agent" : agent_);
    diagnostics_->add("drfid", this, &DrfidAgentNodelet::diagnose);
    timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
  }

 private:
  void onEdge(const rescue_msgs::RfidEdge::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    // Kept until the tag has been read and written: the reader sees the tag a few times while the agent passes
    // over it, and a read or write can fail at the edge of its range.
    pending_[m->to_uid] = m;
    // The agent's own dead-reckoned pose at each tag, in the map: gives each edge's heading for north alignment.
    auto from = own_pose_.find(idOf(m->from_uid));
    const Eigen::Vector3d d(m->displacement.x, m->displacement.y, m->displacement.theta);
    if (from != own_pose_.end() && d.allFinite()) own_pose_[idOf(m->to_uid)] = composePose(from->second, d);
    attempt(m->to_uid);
  }

  void onDetection(const rescue_msgs::RfidDetection::ConstPtr& d) {
    std::lock_guard<std::mutex> l(mutex_);
    if (pending_.count(d->uid)) attempt(d->uid);
    // Passed it: a pending edge of another tag can no longer be written.
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (it->first != d->uid && it->second->t_to + ros::Duration(give_up_after_) < d->header.stamp) {
        ++given_up_;
        NODELET_WARN("drfid: gave up writing tag %s (out of reach since the read)", it->first.c_str());
        it = pending_.erase(it);
      } else {
        ++it;
      }
    }
  }

  void attempt(const std::string& tag_uid) {
    const rescue_msgs::RfidEdge::ConstPtr m = pending_.at(tag_uid);
    uid_of_[idOf(m->to_uid)] = m->to_uid;
    uid_of_[idOf(m->from_uid)] = m->from_uid;
    const uint32_t tag_id = idOf(m->to_uid);
    // Never wait here: this callback shares the manager's threads with the pose tracker.
    if (!read_.exists()) {
      ++service_failures_;
      NODELET_WARN_THROTTLE(10.0, "drfid: no tag reader service %s", read_.getService().c_str());
      pending_.erase(tag_uid);
      return;
    }
    rescue_msgs::ReadTag rd;
    rd.request.uid = m->to_uid;
    rd.request.offset = 0;
    rd.request.length = static_cast<uint16_t>(memory_bytes_);
    if (!read_.call(rd) || !rd.response.success) {
      ++read_retries_;
      return;  // tried again at the next read of this tag
    }
    std::string why;
    auto image = decodeDrfid(rd.response.memory.data, tag_id, &why);
    if (!image) {
      // Never merge what cannot be trusted. A tag whose image is damaged (CRC) is ours to rewrite; anything else
      // (another system's data, an image copied from another tag) is left as it is.
      ++rejected_images_;
      NODELET_WARN("drfid: tag %s holds no valid DRFID image (%s)", m->to_uid.c_str(), why.c_str());
      if (why.find("CRC") == std::string::npos) {
        pending_.erase(tag_uid);
        return;
      }
      image = DrfidTagImage();
      image->tag = tag_id;
    }
    Eigen::Matrix3d cov = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m->covariance.data());
    Eigen::Vector3d d(m->displacement.x, m->displacement.y, m->displacement.theta);
    auto from = own_pose_.find(idOf(m->from_uid));
    if (north_aligned_ && from != own_pose_.end()) northAlign(from->second.z(), d, cov, &d, &cov);
    DrfidGraph merged = graph_;
    drfidVisit(&*image, idOf(m->from_uid), d, cov, &merged, drfidCapacity(memory_bytes_));
    rescue_msgs::WriteTag wr;
    wr.request.uid = m->to_uid;
    wr.request.offset = 0;
    wr.request.data = encodeDrfid(*image, memory_bytes_);
    if (!write_.call(wr) || !wr.response.success) {
      ++write_retries_;
      return;  // nothing taken over: the tag still holds its old image, tried again at its next read
    }
    ++writes_;
    graph_ = merged;  // what the tag knew is ours only once the tag knows what we know
    pending_.erase(tag_uid);
    publish(*image, m->t_to);
    correctLocally(m->t_to, tag_id);
  }

  // Thesis 4.4: with what it has learned, the agent places every tag it knows (its start fixed).
  void correctLocally(const ros::Time& stamp, uint32_t at_tag) {
    if (!north_aligned_) return;  // entries in each agent's own frames cannot be joined without headings
    std::map<uint32_t, Eigen::Vector2d> guess;
    for (const auto& kv : own_pose_) guess[kv.first] = kv.second.head<2>();
    const auto placed = drfidCorrectPositions(graph_, idOf("start/" + agent_), start_.head<2>(), guess);
    rescue_msgs::RfidGraphPtr out(new rescue_msgs::RfidGraph);
    out->header.stamp = stamp;
    out->header.frame_id = map_frame_;
    out->corrected = true;
    for (const auto& kv : placed) {
      rescue_msgs::RfidNode n;
      n.uid = uid(kv.first);
      n.type = drfidIsStart(kv.first) ? rescue_msgs::RfidNode::START : rescue_msgs::RfidNode::RFID;
      n.pose.x = kv.second.x();
      n.pose.y = kv.second.y();
      out->nodes.push_back(n);  // heading and covariance are not estimated by the position-only correction
    }
    for (const auto& e : graph_.entries()) out->edges.push_back(toMsg(e));
    corrected_pub_.publish(out);
    ++corrections_;
    auto c = placed.find(at_tag);
    auto o = own_pose_.find(at_tag);
    if (c != placed.end() && o != own_pose_.end()) last_shift_ = (c->second - o->second.head<2>()).norm();
  }

  void onLinks(const rescue_msgs::RadioLinks::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    have_links_ = true;
    connected_.clear();
    for (const auto& k : m->links)
      if (k.connected && (k.a == agent_ || k.b == agent_)) connected_.insert(k.a == agent_ ? k.b : k.a);
  }

  void broadcast() {
    std::lock_guard<std::mutex> l(mutex_);
    if (graph_.entries().size() == last_broadcast_size_) return;  // nothing new to tell
    last_broadcast_size_ = graph_.entries().size();
    rescue_msgs::RfidGraphPtr g(new rescue_msgs::RfidGraph);
    g->header.stamp = ros::Time::now();
    g->header.frame_id = agent_;  // the sender
    for (const auto& e : graph_.entries()) g->edges.push_back(toMsg(e));
    exchange_pub_.publish(g);
  }

  void onExchange(const rescue_msgs::RfidGraph::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    const std::string& from = m->header.frame_id;
    if (from == agent_) return;
    // Without any link information every message that arrives counts as a link; with it, only connected agents.
    if (have_links_ && !connected_.count(from)) return;
    size_t added = 0;
    for (const auto& r : m->edges) {
      DrfidEntry e;
      e.from = parseId(r.from_uid);
      e.to = parseId(r.to_uid);
      e.counter = static_cast<uint8_t>(r.counter);
      e.d = Eigen::Vector3d(r.displacement.x, r.displacement.y, r.displacement.theta);
      e.covariance = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r.covariance.data());
      if (!e.d.allFinite() || !e.covariance.allFinite()) continue;
      if (r.from_uid[0] != '*') uid_of_[e.from] = r.from_uid;
      if (r.to_uid[0] != '*') uid_of_[e.to] = r.to_uid;
      added += graph_.add(e);
    }
    if (added) {
      radio_entries_ += added;
      rescue_msgs::RfidGraphPtr g(new rescue_msgs::RfidGraph);
      g->header.stamp = ros::Time::now();
      for (const auto& e : graph_.entries()) g->edges.push_back(toMsg(e));
      graph_pub_.publish(g);
      correctLocally(ros::Time::now(), 0);
    }
  }

  // Inverse of uid(): a full UID, start/<agent>, or "*XXXXXXXX" for a tag or start known only by its key.
  static uint32_t parseId(const std::string& s) {
    if (!s.empty() && s[0] == '*') return static_cast<uint32_t>(std::strtoul(s.c_str() + 1, nullptr, 16));
    return idOf(s);
  }

  std::string uid(uint32_t key) const {
    auto it = uid_of_.find(key);
    if (it != uid_of_.end()) return it->second;
    char buf[24];
    std::snprintf(buf, sizeof buf, "*%08X", key);  // known only by its key (from another agent's edge)
    return buf;
  }

  rescue_msgs::RfidEdge toMsg(const DrfidEntry& e) const {
    rescue_msgs::RfidEdge r;
    r.from_uid = uid(e.from);
    r.to_uid = uid(e.to);
    r.counter = e.counter;
    r.displacement.x = e.d.x(), r.displacement.y = e.d.y(), r.displacement.theta = e.d.z();
    for (int i = 0; i < 9; ++i) r.covariance[i] = e.covariance(i / 3, i % 3);
    r.kind = rescue_msgs::RfidEdge::ODOMETRY;
    return r;
  }

  void publish(const DrfidTagImage& image, const ros::Time& stamp) {
    rescue_msgs::DrfidTagImagePtr img(new rescue_msgs::DrfidTagImage);
    img->header.stamp = stamp;
    img->uid = uid(image.tag);
    img->counter = image.counter;
    for (size_t i = 0; i < image.entries.size(); ++i) {
      rescue_msgs::DrfidEntry e;
      e.role = image.managed[i] ? rescue_msgs::DrfidEntry::MANAGED : rescue_msgs::DrfidEntry::PROPAGATED;
      e.managing_uid = uid(image.entries[i].to);
      e.edge = toMsg(image.entries[i]);
      img->entries.push_back(e);
    }
    image_pub_.publish(img);
    rescue_msgs::RfidGraphPtr g(new rescue_msgs::RfidGraph);
    g->header.stamp = stamp;
    g->corrected = false;
    for (const auto& e : graph_.entries()) g->edges.push_back(toMsg(e));
    graph_pub_.publish(g);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> l(mutex_);
    if (service_failures_ > 0) s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no tag reader service");
    else if (given_up_ > 0) s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "some tags could not be written in passing");
    else if (rejected_images_ > 0) s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "tags with invalid images seen");
    else s.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
    s.add("tags written", writes_);
    s.add("entries known", graph_.entries().size());
    s.add("invalid tag images (not merged)", rejected_images_);
    s.add("reader service missing", service_failures_);
    s.add("read retries", read_retries_);
    s.add("write retries", write_retries_);
    s.add("tags given up", given_up_);
    s.add("tags pending", pending_.size());
    s.add("entries received by radio", radio_entries_);
    s.add("agents in radio contact", connected_.size());
    s.add("local corrections", corrections_);
    s.add("shift of the last tag by the local correction (m)", last_shift_);
  }

  int memory_bytes_ = 256;          // bytes of user memory per tag (2048 bit, thesis)
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();   // the agent's start in the map (m, m, rad)
  bool north_aligned_ = true;
  std::string map_frame_ = "map";
  std::map<uint32_t, Eigen::Vector3d> own_pose_;     // dead-reckoned pose at each own tag, map (m, m, rad)
  unsigned long corrections_ = 0;
  double last_shift_ = 0.0;
  ros::Publisher corrected_pub_;
  std::string agent_;
  DrfidGraph graph_;
  std::map<uint32_t, std::string> uid_of_;
  std::mutex mutex_;
  unsigned long writes_ = 0, rejected_images_ = 0, service_failures_ = 0, read_retries_ = 0, write_retries_ = 0,
                given_up_ = 0;
  double give_up_after_ = 3.0;  // s after its read before a pending tag is given up
  std::map<std::string, rescue_msgs::RfidEdge::ConstPtr> pending_;
  bool radio_exchange_ = true, have_links_ = false;
  double exchange_period_ = 2.0;  // s between broadcasts of the agent's entries (only when it learned something)
  size_t last_broadcast_size_ = 0;
  unsigned long radio_entries_ = 0;
  std::set<std::string> connected_;
  ros::Publisher exchange_pub_;
  ros::Subscriber exchange_sub_, links_sub_;
  ros::WallTimer exchange_timer_;
  ros::Subscriber det_sub_;
  ros::ServiceClient read_, write_;
  ros::Publisher graph_pub_, image_pub_;
  ros::Subscriber sub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer timer_;
};

}  // namespace rescue_slam

PLUGINLIB_EXPORT_CLASS(rescue_slam::DrfidAgentNodelet, nodelet::Nodelet)
