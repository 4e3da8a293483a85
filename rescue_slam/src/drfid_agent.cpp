#include "rescue_slam/drfid_agent.h"

#include <cstdio>
#include <cstdlib>

#include "rescue_common/se2.h"

namespace rescue_slam {

DrfidAgent::DrfidAgent(const DrfidAgentOptions& options) : o_(options) {
  const std::string start = "start/" + o_.agent;
  own_pose_[drfidKey(start)] = o_.start;
  uid_of_[drfidKey(start)] = start;
}

bool DrfidAgent::addEdge(const DrfidOwnEdge& e) {
  if (!e.d.allFinite() || !e.covariance.allFinite() || e.to_uid.empty() || e.from_uid.empty()) return false;
  // Kept until the tag has been read and written: the reader sees the tag a few times while the agent passes over
  // it, and a read or write can fail at the edge of its range.
  pending_[e.to_uid] = e;
  uid_of_[drfidKey(e.to_uid)] = e.to_uid;
  uid_of_[drfidKey(e.from_uid)] = e.from_uid;
  // The agent's own dead-reckoned pose at each tag, in the map: gives each edge's heading for north alignment.
  auto from = own_pose_.find(drfidKey(e.from_uid));
  if (from != own_pose_.end()) own_pose_[drfidKey(e.to_uid)] = rescue_common::composePose(from->second, e.d);
  return true;
}

bool DrfidAgent::detected(const std::string& uid, double t, std::vector<std::string>* given_up) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    // Passed it: a pending edge of another tag can no longer be written (a visit under way finishes first).
    if (it->first != uid && it->second.t_to + o_.give_up_after < t && !underway_.count(it->first)) {
      ++stats_.given_up;
      if (given_up) given_up->push_back(it->first);
      const std::string gone = it->first;
      ++it;
      keepUnwritten(gone);
    } else {
      ++it;
    }
  }
  return pending_.count(uid) != 0;
}

std::optional<DrfidAgent::Visit> DrfidAgent::beginVisit(const std::string& uid) {
  if (!pending_.count(uid) || underway_.count(uid)) return std::nullopt;
  Underway u;
  u.token = next_token_++;
  underway_[uid] = u;
  return Visit{uid, o_.tag_memory_bytes, u.token};
}

std::optional<std::vector<uint8_t>> DrfidAgent::afterRead(const Visit& v, bool ok, const std::vector<uint8_t>& memory,
                                                          std::string* why) {
  auto u = underway_.find(v.uid);
  auto p = pending_.find(v.uid);
  if (u == underway_.end() || u->second.token != v.token || p == pending_.end()) {
    if (why) *why = "no such visit";
    return std::nullopt;
  }
  if (!ok) {
    ++stats_.read_retries;
    underway_.erase(u);
    if (why) *why = "read failed";
    return std::nullopt;  // tried again at the next read of this tag
  }
  const DrfidOwnEdge& e = p->second;
  const uint32_t tag = drfidKey(e.to_uid);
  std::string err;
  auto image = decodeDrfid(memory, tag, &err);
  if (!image) {
    // Never merge what cannot be trusted. A tag whose image is damaged (CRC) is ours to rewrite; anything else is
    // left as it is.
    ++stats_.rejected_images;
    if (why) *why = err;
    if (err.find("CRC") == std::string::npos) {
      ++stats_.foreign_skipped;
      underway_.erase(u);
      keepUnwritten(e.to_uid);
      return std::nullopt;
    }
    image = DrfidTagImage();
    image->tag = tag;
  }
  Eigen::Vector3d d = e.d;
  Eigen::Matrix3d cov = e.covariance;
  auto from = own_pose_.find(drfidKey(e.from_uid));
  if (o_.north_aligned && from != own_pose_.end()) northAlign(from->second.z(), e.d, e.covariance, &d, &cov);
  u->second.merged = graph_;
  drfidVisit(&*image, drfidKey(e.from_uid), d, cov, &u->second.merged, drfidCapacity(o_.tag_memory_bytes));
  u->second.image = *image;
  u->second.have_write = true;
  return encodeDrfid(*image, o_.tag_memory_bytes);
}

bool DrfidAgent::afterWrite(const Visit& v, bool ok) {
  auto u = underway_.find(v.uid);
  if (u == underway_.end() || u->second.token != v.token || !u->second.have_write) return false;
  if (!ok) {
    ++stats_.write_retries;
    underway_.erase(u);
    return false;  // nothing taken over: the tag still holds its old image
  }
  ++stats_.writes;
  graph_ = u->second.merged;  // what the tag knew is ours only once the tag knows what we know
  last_image_ = u->second.image;
  underway_.erase(u);
  pending_.erase(v.uid);
  correct(drfidKey(v.uid));
  return true;
}

bool DrfidAgent::commitWithoutTag(const std::string& uid) {
  if (!pending_.count(uid) || underway_.count(uid)) return false;
  mergeOwn(uid);
  return true;
}

void DrfidAgent::keepUnwritten(const std::string& uid) {
  if (!pending_.count(uid)) return;
  ++stats_.kept_unwritten;
  mergeOwn(uid);
}

void DrfidAgent::mergeOwn(const std::string& uid) {
  auto p = pending_.find(uid);
  const DrfidOwnEdge& e = p->second;
  Eigen::Vector3d d = e.d;
  Eigen::Matrix3d cov = e.covariance;
  auto from = own_pose_.find(drfidKey(e.from_uid));
  if (o_.north_aligned && from != own_pose_.end()) northAlign(from->second.z(), e.d, e.covariance, &d, &cov);
  // The same merge as a visit, against a tag that knows nothing: only the own entry is added.
  DrfidTagImage blank;
  blank.tag = drfidKey(uid);
  drfidVisit(&blank, drfidKey(e.from_uid), d, cov, &graph_, drfidCapacity(o_.tag_memory_bytes));
  pending_.erase(p);
  correct(drfidKey(uid));
}

void DrfidAgent::abandon(const Visit& v) {
  auto u = underway_.find(v.uid);
  if (u == underway_.end() || u->second.token != v.token) return;
  underway_.erase(u);
  keepUnwritten(v.uid);
}

size_t DrfidAgent::receive(const std::vector<DrfidEntry>& entries, const std::map<uint32_t, std::string>& names) {
  size_t added = 0;
  for (const auto& e : entries) {
    if (!e.d.allFinite() || !e.covariance.allFinite()) continue;
    added += graph_.add(e);
  }
  for (const auto& kv : names)
    if (!kv.second.empty() && kv.second[0] != '*') uid_of_[kv.first] = kv.second;
  if (added) {
    stats_.radio_entries += added;
    correct(0);
  }
  return added;
}

void DrfidAgent::correct(uint32_t at_tag) {
  // Entries in each agent's own frames cannot be joined without headings.
  if (!o_.north_aligned) return;
  std::map<uint32_t, Eigen::Vector2d> guess;
  for (const auto& kv : own_pose_) guess[kv.first] = kv.second.head<2>();
  corrected_ = drfidCorrectPositions(graph_, drfidKey("start/" + o_.agent), o_.start.head<2>(), guess);
  ++stats_.corrections;
  auto c = corrected_.find(at_tag);
  auto o = own_pose_.find(at_tag);
  if (c != corrected_.end() && o != own_pose_.end()) stats_.last_shift = (c->second - o->second.head<2>()).norm();
}

std::string DrfidAgent::uidOf(uint32_t key) const {
  auto it = uid_of_.find(key);
  if (it != uid_of_.end()) return it->second;
  char buf[24];
  std::snprintf(buf, sizeof buf, "*%08X", key);
  return buf;
}

uint32_t DrfidAgent::keyOf(const std::string& s) {
  if (!s.empty() && s[0] == '*') return static_cast<uint32_t>(std::strtoul(s.c_str() + 1, nullptr, 16));
  return drfidKey(s);
}

}  // namespace rescue_slam
