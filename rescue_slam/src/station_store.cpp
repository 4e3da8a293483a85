#include "rescue_slam/station_store.h"

#include <sqlite3.h>

#include <cstdio>
#include <sstream>

namespace rescue_slam {

struct StationStore::Impl {
  sqlite3* db = nullptr;
  std::vector<std::tuple<std::string, double, Eigen::Vector3d>> odometry;  // queued

  bool exec(const std::string& sql, std::string* error) {
    char* msg = nullptr;
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &msg) == SQLITE_OK) return true;
    if (error) *error = std::string("sqlite: ") + (msg ? msg : "?");
    sqlite3_free(msg);
    return false;
  }
  bool fail(std::string* error) {
    if (error) *error = std::string("sqlite: ") + sqlite3_errmsg(db);
    return false;
  }
};

namespace {
// Statements with their finalisation tied to scope.
struct Statement {
  sqlite3_stmt* st = nullptr;
  Statement(sqlite3* db, const char* sql) { sqlite3_prepare_v2(db, sql, -1, &st, nullptr); }
  ~Statement() { sqlite3_finalize(st); }
  operator sqlite3_stmt*() const { return st; }
};

std::string text(sqlite3_stmt* st, int col) {
  const unsigned char* t = sqlite3_column_text(st, col);
  return t ? reinterpret_cast<const char*>(t) : "";
}

std::string covarianceText(const Eigen::Matrix3d& c) {
  std::ostringstream s;
  s.precision(17);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s << (i || j ? " " : "") << c(i, j);
  return s.str();
}

Eigen::Matrix3d covarianceOf(const std::string& text) {
  std::istringstream s(text);
  Eigen::Matrix3d c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s >> c(i, j);
  return c;
}
}  // namespace

StationStore::StationStore() : impl_(new Impl) {}
StationStore::~StationStore() {
  if (impl_->db) {
    flushOdometry(nullptr);
    sqlite3_close(impl_->db);
  }
}
bool StationStore::isOpen() const { return impl_->db != nullptr; }

bool StationStore::open(const std::string& path, std::string* error) {
  if (sqlite3_open(path.c_str(), &impl_->db) != SQLITE_OK) {
    if (error) *error = "cannot open " + path + ": " + sqlite3_errmsg(impl_->db);
    sqlite3_close(impl_->db);
    impl_->db = nullptr;
    return false;
  }
  sqlite3_busy_timeout(impl_->db, 5000);  // the command post and the registry write the same file
  auto fail = [&](const std::string& why) {
    if (error) *error = path + ": " + why;
    sqlite3_close(impl_->db);
    impl_->db = nullptr;
    return false;
  };
  std::string e;
  if (!impl_->exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL;", &e)) return fail(e);
  if (!impl_->exec("CREATE TABLE IF NOT EXISTS schema_versions(component TEXT PRIMARY KEY, version INTEGER NOT NULL);",
                   &e))
    return fail(e);
  int version = 0;
  {
    Statement st(impl_->db, "SELECT version FROM schema_versions WHERE component = 'rfid_slam_station';");
    if (st && sqlite3_step(st) == SQLITE_ROW) version = sqlite3_column_int(st, 0);
  }
  if (version > kStationStoreSchemaVersion)
    return fail("the station's schema version " + std::to_string(version) + " is newer than this build's " +
                std::to_string(kStationStoreSchemaVersion) + "; refusing to write it");
  if (version < 1) {
    // 0 -> 1: edges, alignments, odometry, the last solution.
    if (!impl_->exec(
            "BEGIN IMMEDIATE;"
            "CREATE TABLE station_edges(seq INTEGER PRIMARY KEY, agent TEXT NOT NULL, from_uid TEXT, to_uid TEXT NOT "
            "NULL, counter INTEGER, t_from REAL, t_to REAL NOT NULL, x REAL, y REAL, theta REAL, covariance TEXT, "
            "kind INTEGER, UNIQUE(agent, to_uid, t_to));"
            "CREATE TABLE station_alignments(seq INTEGER PRIMARY KEY, agent TEXT NOT NULL, x REAL, y REAL, theta REAL,"
            " t REAL);"
            "CREATE TABLE station_odometry(agent TEXT NOT NULL, t REAL NOT NULL, x REAL, y REAL, yaw REAL,"
            " PRIMARY KEY(agent, t));"
            "CREATE TABLE station_solution(id INTEGER PRIMARY KEY CHECK(id = 1), t REAL, chi2 REAL, vertices INTEGER);"
            "CREATE TABLE station_vertices(id INTEGER PRIMARY KEY, uid TEXT, agent TEXT, t REAL, x REAL, y REAL,"
            " theta REAL);"
            "INSERT OR REPLACE INTO schema_versions VALUES('rfid_slam_station', 1);"
            "COMMIT;",
            &e)) {
      impl_->exec("ROLLBACK;", nullptr);
      return fail("migration to schema 1: " + e);
    }
  }
  return true;
}

bool StationStore::load(StationSnapshot* out, std::string* error) const {
  if (!impl_->db) return false;
  *out = StationSnapshot();
  {
    Statement st(impl_->db,
                 "SELECT agent, from_uid, to_uid, counter, t_from, t_to, x, y, theta, covariance, kind FROM "
                 "station_edges ORDER BY seq;");
    if (!st) return impl_->fail(error);
    while (sqlite3_step(st) == SQLITE_ROW) {
      StoredEdge e;
      e.agent = text(st, 0), e.from_uid = text(st, 1), e.to_uid = text(st, 2);
      e.counter = static_cast<uint32_t>(sqlite3_column_int64(st, 3));
      e.t_from = sqlite3_column_double(st, 4), e.t_to = sqlite3_column_double(st, 5);
      e.displacement = {sqlite3_column_double(st, 6), sqlite3_column_double(st, 7), sqlite3_column_double(st, 8)};
      e.covariance = covarianceOf(text(st, 9));
      e.kind = sqlite3_column_int(st, 10);
      out->edges.push_back(e);
    }
  }
  {
    Statement st(impl_->db, "SELECT agent, x, y, theta FROM station_alignments ORDER BY seq;");
    while (st && sqlite3_step(st) == SQLITE_ROW)
      out->starts[text(st, 0)] = {sqlite3_column_double(st, 1), sqlite3_column_double(st, 2),
                                  sqlite3_column_double(st, 3)};
  }
  {
    Statement st(impl_->db, "SELECT agent, t, x, y, yaw FROM station_odometry ORDER BY agent, t;");
    while (st && sqlite3_step(st) == SQLITE_ROW)
      out->odometry[text(st, 0)].emplace_back(
          sqlite3_column_double(st, 1),
          Eigen::Vector3d(sqlite3_column_double(st, 2), sqlite3_column_double(st, 3), sqlite3_column_double(st, 4)));
  }
  {
    Statement st(impl_->db, "SELECT chi2 FROM station_solution WHERE id = 1;");
    if (st && sqlite3_step(st) == SQLITE_ROW) out->have_solution = true, out->chi2 = sqlite3_column_double(st, 0);
  }
  {
    Statement st(impl_->db, "SELECT uid, agent, t, x, y, theta FROM station_vertices ORDER BY id;");
    while (st && sqlite3_step(st) == SQLITE_ROW) {
      StoredVertex v;
      v.uid = text(st, 0), v.agent = text(st, 1), v.t = sqlite3_column_double(st, 2);
      v.pose = {sqlite3_column_double(st, 3), sqlite3_column_double(st, 4), sqlite3_column_double(st, 5)};
      out->vertices.push_back(v);
    }
  }
  return true;
}

int StationStore::addEdge(const StoredEdge& e, std::string* error) {
  if (!impl_->db) return -1;
  Statement st(impl_->db,
               "INSERT OR IGNORE INTO station_edges(agent, from_uid, to_uid, counter, t_from, t_to, x, y, theta, "
               "covariance, kind) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?);");
  if (!st) return impl_->fail(error) ? -1 : -1;
  const std::string cov = covarianceText(e.covariance);
  sqlite3_bind_text(st, 1, e.agent.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st, 2, e.from_uid.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st, 3, e.to_uid.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(st, 4, e.counter);
  sqlite3_bind_double(st, 5, e.t_from);
  sqlite3_bind_double(st, 6, e.t_to);
  sqlite3_bind_double(st, 7, e.displacement.x());
  sqlite3_bind_double(st, 8, e.displacement.y());
  sqlite3_bind_double(st, 9, e.displacement.z());
  sqlite3_bind_text(st, 10, cov.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(st, 11, e.kind);
  if (sqlite3_step(st) != SQLITE_DONE) {
    impl_->fail(error);
    return -1;
  }
  return sqlite3_changes(impl_->db) > 0 ? 1 : 0;
}

bool StationStore::addAlignment(const std::string& agent, const Eigen::Vector3d& start, double t, std::string* error) {
  if (!impl_->db) return false;
  Statement st(impl_->db, "INSERT INTO station_alignments(agent, x, y, theta, t) VALUES(?, ?, ?, ?, ?);");
  if (!st) return impl_->fail(error);
  sqlite3_bind_text(st, 1, agent.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_double(st, 2, start.x());
  sqlite3_bind_double(st, 3, start.y());
  sqlite3_bind_double(st, 4, start.z());
  sqlite3_bind_double(st, 5, t);
  return sqlite3_step(st) == SQLITE_DONE || impl_->fail(error);
}

void StationStore::queueOdometry(const std::string& agent, double t, const Eigen::Vector3d& pose) {
  impl_->odometry.emplace_back(agent, t, pose);
}

bool StationStore::flushOdometry(std::string* error) {
  if (!impl_->db || impl_->odometry.empty()) return impl_->db != nullptr;
  std::string e;
  if (!impl_->exec("BEGIN IMMEDIATE;", &e)) {
    if (error) *error = e;
    return false;  // kept queued for the next flush
  }
  {
    Statement st(impl_->db, "INSERT OR IGNORE INTO station_odometry(agent, t, x, y, yaw) VALUES(?, ?, ?, ?, ?);");
    for (const auto& o : impl_->odometry) {
      sqlite3_reset(st);
      sqlite3_bind_text(st, 1, std::get<0>(o).c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_double(st, 2, std::get<1>(o));
      sqlite3_bind_double(st, 3, std::get<2>(o).x());
      sqlite3_bind_double(st, 4, std::get<2>(o).y());
      sqlite3_bind_double(st, 5, std::get<2>(o).z());
      if (sqlite3_step(st) != SQLITE_DONE) {
        impl_->fail(error);
        impl_->exec("ROLLBACK;", nullptr);
        return false;
      }
    }
  }
  if (!impl_->exec("COMMIT;", &e)) {
    if (error) *error = e;
    impl_->exec("ROLLBACK;", nullptr);
    return false;
  }
  impl_->odometry.clear();
  return true;
}

bool StationStore::saveSolution(double chi2, const std::vector<StoredVertex>& vertices, double t, std::string* error) {
  if (!impl_->db) return false;
  std::string e;
  if (!impl_->exec("BEGIN IMMEDIATE; DELETE FROM station_vertices;", &e)) {
    impl_->exec("ROLLBACK;", nullptr);
    if (error) *error = e;
    return false;
  }
  {
    Statement st(impl_->db, "INSERT INTO station_vertices(uid, agent, t, x, y, theta) VALUES(?, ?, ?, ?, ?, ?);");
    for (const StoredVertex& v : vertices) {
      sqlite3_reset(st);
      sqlite3_bind_text(st, 1, v.uid.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(st, 2, v.agent.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_double(st, 3, v.t);
      sqlite3_bind_double(st, 4, v.pose.x());
      sqlite3_bind_double(st, 5, v.pose.y());
      sqlite3_bind_double(st, 6, v.pose.z());
      if (sqlite3_step(st) != SQLITE_DONE) {
        impl_->fail(error);
        impl_->exec("ROLLBACK;", nullptr);
        return false;
      }
    }
  }
  Statement st(impl_->db, "INSERT OR REPLACE INTO station_solution(id, t, chi2, vertices) VALUES(1, ?, ?, ?);");
  sqlite3_bind_double(st, 1, t);
  sqlite3_bind_double(st, 2, chi2);
  sqlite3_bind_int64(st, 3, static_cast<sqlite3_int64>(vertices.size()));
  if (sqlite3_step(st) != SQLITE_DONE || !impl_->exec("COMMIT;", &e)) {
    impl_->fail(error);
    impl_->exec("ROLLBACK;", nullptr);
    return false;
  }
  return true;
}

}  // namespace rescue_slam
