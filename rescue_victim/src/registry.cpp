#include "rescue_victim/registry.h"

#include <opencv2/imgcodecs.hpp>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace rescue_victim {

std::vector<std::string> Victim::agents() const {
  std::vector<std::string> a;
  for (const VictimDetection& d : detections)
    if (std::find(a.begin(), a.end(), d.agent) == a.end()) a.push_back(d.agent);
  return a;
}

double Victim::firstSeen() const {
  double t = detections.empty() ? 0.0 : detections[0].stamp;
  for (const VictimDetection& d : detections) t = std::min(t, d.stamp);
  return t;
}

bool Trajectory::at(double t, double tolerance, Eigen::Vector3d* pose) const {
  if (stamps.empty() || stamps.size() != poses.size() || !std::isfinite(t)) return false;
  if (t < stamps.front() - tolerance || t > stamps.back() + tolerance) return false;
  const size_t k = std::lower_bound(stamps.begin(), stamps.end(), t) - stamps.begin();
  if (k == 0) return *pose = poses.front(), true;
  if (k == stamps.size()) return *pose = poses.back(), true;
  const double dt = stamps[k] - stamps[k - 1];
  const double a = dt > 0.0 ? (t - stamps[k - 1]) / dt : 0.0;
  const Eigen::Vector3d &p = poses[k - 1], &q = poses[k];
  const double dyaw = std::remainder(q.z() - p.z(), 2.0 * M_PI);
  *pose = Eigen::Vector3d(p.x() + a * (q.x() - p.x()), p.y() + a * (q.y() - p.y()),
                          std::remainder(p.z() + a * dyaw, 2.0 * M_PI));
  return true;
}

Eigen::Vector2d VictimRegistry::correctedOf(const VictimDetection& d, bool* on_trajectory) const {
  if (on_trajectory) *on_trajectory = false;
  if (d.in_robot.allFinite()) {
    auto tr = trajectories_.find(d.agent);
    Eigen::Vector3d pose;
    if (tr != trajectories_.end() && tr->second.at(d.stamp, options_.trajectory_tolerance, &pose)) {
      if (on_trajectory) *on_trajectory = true;
      const double c = std::cos(pose.z()), s = std::sin(pose.z());
      return pose.head<2>() +
             Eigen::Vector2d(c * d.in_robot.x() - s * d.in_robot.y(), s * d.in_robot.x() + c * d.in_robot.y());
    }
  }
  if (d.tag_uid.empty()) return d.position;
  auto it = tags_.find(d.tag_uid);
  return (it != tags_.end() ? it->second : d.tag_position) + d.tag_offset;
}

void VictimRegistry::recompute(Victim* v) const {
  v->position.setZero();
  v->corrected.setZero();
  v->confidence = 0.0;
  v->on_trajectory = 0;
  for (size_t k = 0; k < v->detections.size(); ++k) {
    bool on = false;
    v->position += v->detections[k].position / double(v->detections.size());
    v->corrected += correctedOf(v->detections[k], &on) / double(v->detections.size());
    v->on_trajectory += on;
    if (v->detections[k].confidence >= v->confidence) v->confidence = v->detections[k].confidence, v->best = k;
  }
}

uint32_t VictimRegistry::add(const VictimDetection& d, std::string* error) {
  if (!d.position.allFinite() || !d.tag_offset.allFinite() || !d.tag_position.allFinite() ||
      d.in_robot.array().isInf().any()) {
    if (error) *error = "detection " + d.agent + "/" + std::to_string(d.report_id) + " has no finite position";
    return 0;
  }
  const Eigen::Vector2d c = correctedOf(d);
  Victim* best = nullptr;
  double best_d = options_.merge_distance;
  for (Victim& v : victims_) {
    const double dist = (v.corrected - c).norm();
    if (dist <= best_d) best_d = dist, best = &v;
  }
  if (!best) {
    victims_.emplace_back();
    best = &victims_.back();
    best->id = next_id_++;
  }
  // Crops: kept for each agent's most confident detection only (memory; the store keeps the same).
  VictimDetection kept = d;
  for (VictimDetection& o : best->detections)
    if (o.agent == d.agent && !o.color.empty()) {
      if (o.confidence >= d.confidence)
        kept.color = cv::Mat(), kept.thermal = cv::Mat();
      else
        o.color = cv::Mat(), o.thermal = cv::Mat();
    }
  best->detections.push_back(kept);
  recompute(best);
  return best->id;
}

void VictimRegistry::setTagPositions(const std::map<std::string, Eigen::Vector2d>& tags) {
  for (const auto& kv : tags) tags_[kv.first] = kv.second;
  for (Victim& v : victims_) recompute(&v);
}

void VictimRegistry::setTrajectory(const std::string& agent, const Trajectory& trajectory) {
  trajectories_[agent] = trajectory;
  for (Victim& v : victims_)
    for (const VictimDetection& d : v.detections)
      if (d.agent == agent) {
        recompute(&v);
        break;
      }
}

bool VictimRegistry::review(uint32_t id, int state, const std::string& note, std::string* error) {
  if (state != VICTIM_CONFIRMED && state != VICTIM_DISCARDED) {
    if (error) *error = "action must be CONFIRM (1) or DISCARD (2), not " + std::to_string(state);
    return false;
  }
  for (Victim& v : victims_)
    if (v.id == id) {
      v.state = state;
      v.note = note;
      return true;
    }
  if (error) *error = "no victim with id " + std::to_string(id);
  return false;
}

const Victim* VictimRegistry::find(uint32_t id) const {
  for (const Victim& v : victims_)
    if (v.id == id) return &v;
  return nullptr;
}

void VictimRegistry::restore(const Victim& v) {
  victims_.push_back(v);
  recompute(&victims_.back());
  next_id_ = std::max(next_id_, v.id + 1);
}

struct VictimStore::Impl {
  sqlite3* db = nullptr;
  bool exec(const std::string& sql, std::string* error) {
    char* msg = nullptr;
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &msg) != SQLITE_OK) {
      if (error) *error = std::string("sqlite: ") + (msg ? msg : "error") + " in: " + sql.substr(0, 60);
      sqlite3_free(msg);
      return false;
    }
    return true;
  }
  ~Impl() {
    if (db) sqlite3_close(db);
  }
};

VictimStore::VictimStore() : impl_(new Impl) {}
VictimStore::~VictimStore() = default;
bool VictimStore::isOpen() const { return impl_->db != nullptr; }

namespace {
std::vector<uint8_t> png(const cv::Mat& m) {
  std::vector<uint8_t> buf;
  if (!m.empty()) cv::imencode(".png", m, buf);
  return buf;
}
cv::Mat unpng(const void* data, int bytes, int flags) {
  if (!data || bytes <= 0) return cv::Mat();
  const cv::Mat raw(1, bytes, CV_8U, const_cast<void*>(data));
  return cv::imdecode(raw, flags);
}
}  // namespace

bool VictimStore::open(const std::string& path, VictimRegistry* registry, std::string* error) {
  if (sqlite3_open(path.c_str(), &impl_->db) != SQLITE_OK) {
    if (error) *error = "cannot open the victim store " + path + ": " + sqlite3_errmsg(impl_->db);
    sqlite3_close(impl_->db);
    impl_->db = nullptr;
    return false;
  }
  auto fail = [&](const std::string& why) {
    if (error) *error = "victim store " + path + ": " + why;
    sqlite3_close(impl_->db);
    impl_->db = nullptr;
    return false;
  };
  std::string e;
  sqlite3_busy_timeout(impl_->db, 5000);  // the station and the command post write the same mission store
  if (!impl_->exec("PRAGMA journal_mode=WAL;", &e)) return fail(e);
  // The schema version lives in the mission store's schema_versions (one row per component); a database of schema 1
  // or 2 kept it in a table of its own, schema_version, which is moved over.
  if (!impl_->exec("CREATE TABLE IF NOT EXISTS schema_versions(component TEXT PRIMARY KEY, version INTEGER NOT NULL);",
                   &e))
    return fail(e);
  sqlite3_stmt* st = nullptr;
  int version = 0;
  sqlite3_prepare_v2(impl_->db, "SELECT version FROM schema_versions WHERE component = 'victim_registry';", -1, &st,
                     nullptr);
  if (st && sqlite3_step(st) == SQLITE_ROW) version = sqlite3_column_int(st, 0);
  sqlite3_finalize(st);
  st = nullptr;
  if (version == 0 &&
      sqlite3_prepare_v2(impl_->db, "SELECT version FROM schema_version LIMIT 1;", -1, &st, nullptr) == SQLITE_OK) {
    if (sqlite3_step(st) == SQLITE_ROW) version = sqlite3_column_int(st, 0);
  }
  sqlite3_finalize(st);
  if (version > kVictimStoreSchemaVersion)
    return fail("schema version " + std::to_string(version) + " is newer than this build's " +
                std::to_string(kVictimStoreSchemaVersion));
  if (version == 0 &&
      !impl_->exec("BEGIN IMMEDIATE;"
                   "CREATE TABLE victims(id INTEGER PRIMARY KEY, state INTEGER NOT NULL, note TEXT);"
                   "CREATE TABLE detections(victim_id INTEGER NOT NULL, agent TEXT, report_id INTEGER,"
                   " stamp REAL, x REAL, y REAL, tag_uid TEXT, ox REAL, oy REAL, tx REAL, ty REAL, confidence REAL,"
                   " color BLOB, thermal BLOB, rx REAL, ry REAL);"
                   "CREATE TABLE victim_reviews(victim_id INTEGER NOT NULL, state INTEGER NOT NULL, note TEXT, t REAL);"
                   "INSERT OR REPLACE INTO schema_versions VALUES('victim_registry', 3);"
                   "COMMIT;",
                   &e)) {
    impl_->exec("ROLLBACK;", nullptr);
    return fail("creating schema 3: " + e);
  }
  if (version == 1) {
    // 1 -> 2: the victim in the robot's frame; older detections have none (NULL) and keep their tag attachment.
    if (!impl_->exec("BEGIN; ALTER TABLE detections ADD COLUMN rx REAL; ALTER TABLE detections ADD COLUMN ry REAL;"
                     " UPDATE schema_version SET version = 2; COMMIT;",
                     &e)) {
      impl_->exec("ROLLBACK;", nullptr);
      return fail("migration to schema 2: " + e);
    }
    version = 2;
  }
  if (version == 2) {
    // 2 -> 3: the review history, and the version into the mission store's schema_versions.
    if (!impl_->exec(
            "BEGIN IMMEDIATE;"
            "CREATE TABLE victim_reviews(victim_id INTEGER NOT NULL, state INTEGER NOT NULL, note TEXT, t REAL);"
            "INSERT INTO victim_reviews SELECT id, state, note, NULL FROM victims WHERE state != 0;"
            "INSERT OR REPLACE INTO schema_versions VALUES('victim_registry', 3);"
            "DROP TABLE schema_version;"
            "COMMIT;",
            &e)) {
      impl_->exec("ROLLBACK;", nullptr);
      return fail("migration to schema 3: " + e);
    }
  }
  std::map<uint32_t, Victim> loaded;
  sqlite3_prepare_v2(impl_->db, "SELECT id, state, note FROM victims ORDER BY id;", -1, &st, nullptr);
  while (st && sqlite3_step(st) == SQLITE_ROW) {
    Victim v;
    v.id = static_cast<uint32_t>(sqlite3_column_int64(st, 0));
    v.state = sqlite3_column_int(st, 1);
    const unsigned char* note = sqlite3_column_text(st, 2);
    v.note = note ? reinterpret_cast<const char*>(note) : "";
    loaded[v.id] = v;
  }
  sqlite3_finalize(st);
  sqlite3_prepare_v2(impl_->db,
                     "SELECT victim_id, agent, report_id, stamp, x, y, tag_uid, ox, oy, tx, ty, confidence, color, "
                     "thermal, rx, ry FROM detections ORDER BY rowid;",
                     -1, &st, nullptr);
  while (st && sqlite3_step(st) == SQLITE_ROW) {
    const uint32_t id = static_cast<uint32_t>(sqlite3_column_int64(st, 0));
    VictimDetection d;
    const unsigned char* agent = sqlite3_column_text(st, 1);
    d.agent = agent ? reinterpret_cast<const char*>(agent) : "";
    d.report_id = static_cast<uint32_t>(sqlite3_column_int64(st, 2));
    d.stamp = sqlite3_column_double(st, 3);
    d.position = {sqlite3_column_double(st, 4), sqlite3_column_double(st, 5)};
    const unsigned char* uid = sqlite3_column_text(st, 6);
    d.tag_uid = uid ? reinterpret_cast<const char*>(uid) : "";
    d.tag_offset = {sqlite3_column_double(st, 7), sqlite3_column_double(st, 8)};
    d.tag_position = {sqlite3_column_double(st, 9), sqlite3_column_double(st, 10)};
    d.confidence = sqlite3_column_double(st, 11);
    d.color = unpng(sqlite3_column_blob(st, 12), sqlite3_column_bytes(st, 12), cv::IMREAD_COLOR);
    d.thermal = unpng(sqlite3_column_blob(st, 13), sqlite3_column_bytes(st, 13), cv::IMREAD_GRAYSCALE);
    if (sqlite3_column_type(st, 14) != SQLITE_NULL && sqlite3_column_type(st, 15) != SQLITE_NULL)
      d.in_robot = {sqlite3_column_double(st, 14), sqlite3_column_double(st, 15)};
    auto it = loaded.find(id);
    if (it != loaded.end()) it->second.detections.push_back(d);
  }
  sqlite3_finalize(st);
  for (auto& kv : loaded)
    if (!kv.second.detections.empty()) registry->restore(kv.second);
  return true;
}

bool VictimStore::saveDetection(uint32_t victim_id, const VictimDetection& d, std::string* error) {
  if (!impl_->db) return false;
  std::string e;
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(impl_->db, "INSERT OR IGNORE INTO victims(id, state, note) VALUES(?, 0, '');", -1, &st, nullptr);
  sqlite3_bind_int64(st, 1, victim_id);
  int rc = sqlite3_step(st);
  sqlite3_finalize(st);
  if (rc != SQLITE_DONE) {
    if (error) *error = std::string("sqlite: ") + sqlite3_errmsg(impl_->db);
    return false;
  }
  sqlite3_prepare_v2(impl_->db, "INSERT INTO detections VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?);", -1,
                     &st, nullptr);
  const std::vector<uint8_t> c = png(d.color), t = png(d.thermal);
  sqlite3_bind_int64(st, 1, victim_id);
  sqlite3_bind_text(st, 2, d.agent.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(st, 3, d.report_id);
  sqlite3_bind_double(st, 4, d.stamp);
  sqlite3_bind_double(st, 5, d.position.x());
  sqlite3_bind_double(st, 6, d.position.y());
  sqlite3_bind_text(st, 7, d.tag_uid.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_double(st, 8, d.tag_offset.x());
  sqlite3_bind_double(st, 9, d.tag_offset.y());
  sqlite3_bind_double(st, 10, d.tag_position.x());
  sqlite3_bind_double(st, 11, d.tag_position.y());
  sqlite3_bind_double(st, 12, d.confidence);
  if (c.empty())
    sqlite3_bind_null(st, 13);
  else
    sqlite3_bind_blob(st, 13, c.data(), static_cast<int>(c.size()), SQLITE_TRANSIENT);
  if (t.empty())
    sqlite3_bind_null(st, 14);
  else
    sqlite3_bind_blob(st, 14, t.data(), static_cast<int>(t.size()), SQLITE_TRANSIENT);
  if (d.in_robot.allFinite()) {
    sqlite3_bind_double(st, 15, d.in_robot.x());
    sqlite3_bind_double(st, 16, d.in_robot.y());
  } else {
    sqlite3_bind_null(st, 15);
    sqlite3_bind_null(st, 16);
  }
  rc = sqlite3_step(st);
  sqlite3_finalize(st);
  if (rc != SQLITE_DONE) {
    if (error) *error = std::string("sqlite: ") + sqlite3_errmsg(impl_->db);
    return false;
  }
  return true;
}

bool VictimStore::saveReview(const Victim& v, double t, std::string* error) {
  if (!impl_->db) return false;
  std::string e;
  if (!impl_->exec("BEGIN IMMEDIATE;", &e)) {
    if (error) *error = e;
    return false;
  }
  bool ok = true;
  for (const char* sql : {"UPDATE victims SET state = ?, note = ? WHERE id = ?;",
                          "INSERT INTO victim_reviews(state, note, victim_id, t) VALUES(?, ?, ?, ?);"}) {
    sqlite3_stmt* st = nullptr;
    sqlite3_prepare_v2(impl_->db, sql, -1, &st, nullptr);
    sqlite3_bind_int(st, 1, v.state);
    sqlite3_bind_text(st, 2, v.note.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(st, 3, v.id);
    if (sqlite3_bind_parameter_count(st) == 4) sqlite3_bind_double(st, 4, t);
    ok = ok && sqlite3_step(st) == SQLITE_DONE;
    sqlite3_finalize(st);
  }
  if (!ok || !impl_->exec("COMMIT;", &e)) {
    if (error) *error = std::string("sqlite: ") + sqlite3_errmsg(impl_->db);
    impl_->exec("ROLLBACK;", nullptr);
    return false;
  }
  return true;
}

std::vector<VictimReview> VictimStore::reviews(uint32_t victim_id) const {
  std::vector<VictimReview> out;
  if (!impl_->db) return out;
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(impl_->db, "SELECT state, note, t FROM victim_reviews WHERE victim_id = ? ORDER BY rowid;", -1,
                     &st, nullptr);
  sqlite3_bind_int64(st, 1, victim_id);
  while (st && sqlite3_step(st) == SQLITE_ROW) {
    VictimReview r;
    r.state = sqlite3_column_int(st, 0);
    const unsigned char* note = sqlite3_column_text(st, 1);
    r.note = note ? reinterpret_cast<const char*>(note) : "";
    r.t = sqlite3_column_type(st, 2) == SQLITE_NULL ? NAN : sqlite3_column_double(st, 2);
    out.push_back(r);
  }
  sqlite3_finalize(st);
  return out;
}

}  // namespace rescue_victim
