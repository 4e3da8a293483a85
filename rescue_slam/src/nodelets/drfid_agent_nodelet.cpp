// DRFID-SLAM on one agent (thesis 4.4, Algorithm 2): on each edge of the agent's edge estimator ("rfid/edges") it
// reads the memory of the tag it has just reached ("rfid/read"), writes its managed edge and the entries the tag
// lacks ("rfid/write"), and takes what the tag knew into its own graph; a corrupt or foreign image is reported and
// never merged. Publishes the agent's union graph (rescue_msgs/RfidGraph on "drfid/graph"), the tag image it wrote
// (rescue_msgs/DrfidTagImage on "drfid/tag_image") and its local correction, the positions of all tags it knows with
// its start fixed ("drfid/corrected_graph", nodes in the map frame). When agents meet in radio range they exchange
// the same entries (union by key) over a shared topic ("/drfid/exchange"), accepted only from agents the radio links
// (parameter radio_links_topic; without one, every agent counts as connected) say are connected. The state machine
// is rescue_slam::DrfidAgent; this nodelet moves messages and calls the reader's services, never while holding its
// lock (a call waits for the reader).
#include <memory>
#include <mutex>
#include <set>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include <rescue_msgs/DrfidTagImage.h>
#include <rescue_msgs/RadioLinks.h>
#include <rescue_msgs/ReadTag.h>
#include <rescue_msgs/RfidDetection.h>
#include <rescue_msgs/RfidEdge.h>
#include <rescue_msgs/RfidGraph.h>
#include <rescue_msgs/WriteTag.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_pace.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_common/team.h"
#include "rescue_slam/drfid_agent.h"
#include "rescue_slam/node_options.h"

namespace rescue_slam {

class DrfidAgentNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    o_ = rescue_common::loadParameters(pnh, drfidAgentParameters());
    DrfidAgentOptions ao;
    ao.agent = rescue_common::tfPrefix(pnh, nh.getNamespace());
    ao.tag_memory_bytes = o_.tag_memory_bytes;
    ao.give_up_after = o_.give_up_after;
    ao.north_aligned = o_.north_aligned;
    ao.tag_memory = o_.tag_memory;
    ao.start = Eigen::Vector3d(o_.start_pose[0], o_.start_pose[1], o_.start_pose[2]);
    // Or the agent's entry of a team file (a rescue_sim scenario is one).
    if (!o_.team_file.empty()) {
      const auto team = rescue_common::loadTeamFile(o_.team_file);
      const rescue_common::TeamMember* me = rescue_common::findMember(team, ao.agent);
      if (!me) throw std::runtime_error("drfid_agent: " + ao.agent + " is not in the team file " + o_.team_file);
      ao.start = me->start;
    }
    agent_.reset(new DrfidAgent(ao));
    corrected_pub_ = nh.advertise<rescue_msgs::RfidGraph>("drfid/corrected_graph", 2, true);
    read_ = nh.serviceClient<rescue_msgs::ReadTag>("rfid/read");
    write_ = nh.serviceClient<rescue_msgs::WriteTag>("rfid/write");
    graph_pub_ = nh.advertise<rescue_msgs::RfidGraph>("drfid/graph", 2, true);
    image_pub_ = nh.advertise<rescue_msgs::DrfidTagImage>("drfid/tag_image", 10);
    sub_ = nh.subscribe("rfid/edges", 50, &DrfidAgentNodelet::onEdge, this);
    det_sub_ = nh.subscribe("rfid/detections", 50, &DrfidAgentNodelet::onDetection, this);
    pace_.init(nh, getName(), det_sub_, 0.0);  // lock-step: a tag is read and written before the agent moves on
    if (o_.radio_exchange) {
      exchange_pub_ = nh.advertise<rescue_msgs::RfidGraph>(o_.exchange_topic, 10);
      exchange_sub_ = nh.subscribe(o_.exchange_topic, 20, &DrfidAgentNodelet::onExchange, this);
      if (!o_.radio_links_topic.empty())
        links_sub_ = nh.subscribe(o_.radio_links_topic, 5, &DrfidAgentNodelet::onLinks, this);
      exchange_timer_ = nh.createWallTimer(ros::WallDuration(o_.exchange_period),
                                           [this](const ros::WallTimerEvent&) { broadcast(); });
    }
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(ao.agent.empty() ? "drfid_agent" : ao.agent);
    diagnostics_->add("drfid", this, &DrfidAgentNodelet::diagnose);
    timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
  }

 private:
  void onEdge(const rescue_msgs::RfidEdge::ConstPtr& m) {
    DrfidOwnEdge e;
    e.from_uid = m->from_uid;
    e.to_uid = m->to_uid;
    e.t_to = m->t_to.toSec();
    e.d = Eigen::Vector3d(m->displacement.x, m->displacement.y, m->displacement.theta);
    e.covariance = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m->covariance.data());
    {
      std::lock_guard<std::mutex> l(mutex_);
      if (!agent_->addEdge(e)) {
        ++bad_edges_;
        NODELET_WARN_THROTTLE(5.0, "drfid: dropped a non-finite edge %s -> %s", m->from_uid.c_str(), m->to_uid.c_str());
        return;
      }
    }
    attempt(m->to_uid);
  }

  void onDetection(const rescue_msgs::RfidDetection::ConstPtr& d) {
    std::vector<std::string> given_up;
    bool go;
    {
      std::lock_guard<std::mutex> l(mutex_);
      go = agent_->detected(d->uid, d->header.stamp.toSec(), &given_up);
    }
    for (const auto& g : given_up)
      NODELET_WARN("drfid: gave up writing tag %s (out of reach since the read); the edge stays in the own graph",
                   g.c_str());
    if (!given_up.empty()) publishKnowledge();
    if (go) attempt(d->uid);
    pace_.processed(d->header.stamp);
  }

  // The agent's graph and local correction, after a change that no visit published.
  void publishKnowledge() {
    rescue_msgs::RfidGraphPtr graph, corrected;
    {
      std::lock_guard<std::mutex> l(mutex_);
      const ros::Time stamp = ros::Time::now();
      graph = graphMsg(stamp);
      corrected = correctedMsg(stamp);
    }
    graph_pub_.publish(graph);
    if (corrected) corrected_pub_.publish(corrected);
  }

  // One visit: read, merge, write. The service calls wait for the reader, so no lock is held across them; a second
  // caller for the same tag meanwhile finds the visit under way and returns.
  void attempt(const std::string& uid) {
    if (!o_.tag_memory) {
      rescue_msgs::RfidGraphPtr graph, corrected;
      {
        std::lock_guard<std::mutex> l(mutex_);
        if (!agent_->commitWithoutTag(uid)) return;
        const ros::Time stamp = ros::Time::now();
        graph = graphMsg(stamp);
        corrected = correctedMsg(stamp);
      }
      graph_pub_.publish(graph);
      if (corrected) corrected_pub_.publish(corrected);
      return;
    }
    std::optional<DrfidAgent::Visit> visit;
    {
      std::lock_guard<std::mutex> l(mutex_);
      visit = agent_->beginVisit(uid);
    }
    if (!visit) return;
    if (!read_.exists()) {
      {
        std::lock_guard<std::mutex> l(mutex_);
        ++service_failures_;
        agent_->abandon(*visit);
      }
      NODELET_WARN_THROTTLE(10.0, "drfid: no tag reader service %s", read_.getService().c_str());
      publishKnowledge();
      return;
    }
    rescue_msgs::ReadTag rd;
    rd.request.uid = uid;
    rd.request.offset = 0;
    rd.request.length = static_cast<uint16_t>(visit->read_length);
    const bool read_ok = read_.call(rd) && rd.response.success;
    std::optional<std::vector<uint8_t>> bytes;
    std::string why;
    {
      std::lock_guard<std::mutex> l(mutex_);
      bytes = agent_->afterRead(*visit, read_ok, rd.response.memory.data, &why);
    }
    if (read_ok && !bytes) {
      NODELET_WARN("drfid: tag %s holds no valid DRFID image (%s); left as it is", uid.c_str(), why.c_str());
      publishKnowledge();  // the edge joined the own graph unwritten
    } else if (read_ok && !why.empty())
      NODELET_WARN("drfid: tag %s: %s; rewritten", uid.c_str(), why.c_str());
    if (!bytes) return;
    rescue_msgs::WriteTag wr;
    wr.request.uid = uid;
    wr.request.offset = 0;
    wr.request.data = *bytes;
    const bool write_ok = write_.call(wr) && wr.response.success;
    rescue_msgs::DrfidTagImagePtr image;
    rescue_msgs::RfidGraphPtr graph, corrected;
    {
      std::lock_guard<std::mutex> l(mutex_);
      if (!agent_->afterWrite(*visit, write_ok)) return;
      const ros::Time stamp = ros::Time::now();
      image = imageMsg(agent_->lastImage(), stamp);
      graph = graphMsg(stamp);
      corrected = correctedMsg(stamp);
    }
    image_pub_.publish(image);
    graph_pub_.publish(graph);
    if (corrected) corrected_pub_.publish(corrected);
  }

  void onLinks(const rescue_msgs::RadioLinks::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    have_links_ = true;
    connected_.clear();
    const std::string& me = agent_->options().agent;
    for (const auto& k : m->links)
      if (k.connected && (k.a == me || k.b == me)) connected_.insert(k.a == me ? k.b : k.a);
  }

  void broadcast() {
    rescue_msgs::RfidGraphPtr g;
    {
      std::lock_guard<std::mutex> l(mutex_);
      if (agent_->graph().entries().size() == last_broadcast_size_) return;  // nothing new to tell
      last_broadcast_size_ = agent_->graph().entries().size();
      g = graphMsg(ros::Time::now());
      g->header.frame_id = agent_->options().agent;  // the sender
    }
    exchange_pub_.publish(g);
  }

  void onExchange(const rescue_msgs::RfidGraph::ConstPtr& m) {
    rescue_msgs::RfidGraphPtr graph, corrected;
    {
      std::lock_guard<std::mutex> l(mutex_);
      const std::string& from = m->header.frame_id;
      if (from == agent_->options().agent) return;
      // Without any link information every message that arrives counts as a link; with it, only connected agents.
      if (have_links_ && !connected_.count(from)) return;
      std::vector<DrfidEntry> entries;
      std::map<uint32_t, std::string> names;
      for (const auto& r : m->edges) {
        DrfidEntry e;
        e.from = DrfidAgent::keyOf(r.from_uid);
        e.to = DrfidAgent::keyOf(r.to_uid);
        e.counter = static_cast<uint8_t>(r.counter);
        e.d = Eigen::Vector3d(r.displacement.x, r.displacement.y, r.displacement.theta);
        e.covariance = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r.covariance.data());
        entries.push_back(e);
        names[e.from] = r.from_uid;
        names[e.to] = r.to_uid;
      }
      if (!agent_->receive(entries, names)) return;
      const ros::Time stamp = ros::Time::now();
      graph = graphMsg(stamp);
      corrected = correctedMsg(stamp);
    }
    graph_pub_.publish(graph);
    if (corrected) corrected_pub_.publish(corrected);
  }

  rescue_msgs::RfidEdge edgeMsg(const DrfidEntry& e) const {
    rescue_msgs::RfidEdge r;
    r.from_uid = agent_->uidOf(e.from);
    r.to_uid = agent_->uidOf(e.to);
    r.counter = e.counter;
    r.displacement.x = e.d.x(), r.displacement.y = e.d.y(), r.displacement.theta = e.d.z();
    for (int i = 0; i < 9; ++i) r.covariance[i] = e.covariance(i / 3, i % 3);
    r.kind = rescue_msgs::RfidEdge::ODOMETRY;
    return r;
  }

  rescue_msgs::RfidGraphPtr graphMsg(const ros::Time& stamp) const {
    rescue_msgs::RfidGraphPtr g(new rescue_msgs::RfidGraph);
    g->header.stamp = stamp;
    g->corrected = false;
    for (const auto& e : agent_->graph().entries()) g->edges.push_back(edgeMsg(e));
    return g;
  }

  // Thesis 4.4: with what it has learned, the agent places every tag it knows (its start fixed).
  rescue_msgs::RfidGraphPtr correctedMsg(const ros::Time& stamp) const {
    if (!o_.north_aligned) return nullptr;
    rescue_msgs::RfidGraphPtr out(new rescue_msgs::RfidGraph);
    out->header.stamp = stamp;
    out->header.frame_id = o_.map_frame;
    out->corrected = true;
    for (const auto& kv : agent_->corrected()) {
      rescue_msgs::RfidNode n;
      n.uid = agent_->uidOf(kv.first);
      n.type = drfidIsStart(kv.first) ? rescue_msgs::RfidNode::START : rescue_msgs::RfidNode::RFID;
      n.pose.x = kv.second.x();
      n.pose.y = kv.second.y();
      out->nodes.push_back(n);  // heading and covariance are not estimated by the position-only correction
    }
    for (const auto& e : agent_->graph().entries()) out->edges.push_back(edgeMsg(e));
    return out;
  }

  rescue_msgs::DrfidTagImagePtr imageMsg(const DrfidTagImage& image, const ros::Time& stamp) const {
    rescue_msgs::DrfidTagImagePtr img(new rescue_msgs::DrfidTagImage);
    img->header.stamp = stamp;
    img->uid = agent_->uidOf(image.tag);
    img->counter = image.counter;
    for (size_t i = 0; i < image.entries.size(); ++i) {
      rescue_msgs::DrfidEntry e;
      e.role = image.managed[i] ? rescue_msgs::DrfidEntry::MANAGED : rescue_msgs::DrfidEntry::PROPAGATED;
      e.managing_uid = agent_->uidOf(image.entries[i].to);
      e.edge = edgeMsg(image.entries[i]);
      img->entries.push_back(e);
    }
    return img;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> l(mutex_);
    const DrfidAgentStats& st = agent_->stats();
    if (service_failures_ > 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no tag reader service");
    else if (st.given_up > 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "some tags could not be written in passing");
    else if (st.rejected_images > 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "tags with invalid images seen");
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
    s.add("tags written", st.writes);
    s.add("entries known", agent_->graph().entries().size());
    s.add("invalid tag images (not merged)", st.rejected_images);
    s.add("foreign tag images left alone", st.foreign_skipped);
    s.add("reader service missing", service_failures_);
    s.add("read retries", st.read_retries);
    s.add("write retries", st.write_retries);
    s.add("tags given up", st.given_up);
    s.add("own edges on no tag (kept in the own graph)", st.kept_unwritten);
    s.add("tags pending", agent_->pendingCount());
    s.add("edges dropped (non-finite)", bad_edges_);
    s.add("entries received by radio", st.radio_entries);
    s.add("agents in radio contact", connected_.size());
    s.add("local corrections", st.corrections);
    s.add("shift of the last tag by the local correction (m)", st.last_shift);
  }

  DrfidAgentNodeOptions o_;
  std::unique_ptr<DrfidAgent> agent_;
  std::mutex mutex_;
  unsigned long service_failures_ = 0, bad_edges_ = 0;
  bool have_links_ = false;
  size_t last_broadcast_size_ = 0;
  std::set<std::string> connected_;
  ros::Publisher corrected_pub_, graph_pub_, image_pub_, exchange_pub_;
  ros::Subscriber sub_, det_sub_, exchange_sub_, links_sub_;
  ros::ServiceClient read_, write_;
  ros::WallTimer exchange_timer_, timer_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  rescue_common::PaceReporter pace_;
};

}  // namespace rescue_slam

PLUGINLIB_EXPORT_CLASS(rescue_slam::DrfidAgentNodelet, nodelet::Nodelet)
