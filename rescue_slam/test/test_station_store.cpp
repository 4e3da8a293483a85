// The station's mission store: what it accepted comes back in order after a reopen, an edge delivered again is
// recognised, odometry is written in batches, the last solution replaces the one before, a newer schema is refused,
// and the tables live beside other components' in the same file.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdio>
#include <string>

#include "rescue_slam/station_store.h"

using namespace rescue_slam;

namespace {
std::string tempPath(const char* name) {
  const std::string p = std::string("/tmp/") + name + "_" + std::to_string(::getpid()) + ".db";
  std::remove(p.c_str());
  std::remove((p + "-wal").c_str());
  std::remove((p + "-shm").c_str());
  return p;
}

StoredEdge edge(const std::string& agent, const std::string& to, double t, double x) {
  StoredEdge e;
  e.agent = agent, e.from_uid = "prev", e.to_uid = to, e.t_from = t - 1.0, e.t_to = t;
  e.displacement = {x, 0.25, -0.125};
  e.covariance << 0.01, 0.001, 0.0, 0.001, 0.02, 0.0, 0.0, 0.0, 1.0 / 3.0;
  e.counter = 7;
  return e;
}
}  // namespace

TEST(StationStore, WhatWasAcceptedComesBackInOrderAndARepeatIsRecognised) {
  const std::string path = tempPath("station_store_roundtrip");
  {
    StationStore s;
    std::string error;
    ASSERT_TRUE(s.open(path, &error)) << error;
    EXPECT_EQ(s.addEdge(edge("zerg1", "A1", 10.0, 1.5), &error), 1);
    EXPECT_EQ(s.addEdge(edge("responder1", "A1", 11.0, 2.5), &error), 1);
    EXPECT_EQ(s.addEdge(edge("zerg1", "A2", 12.0, 3.5), &error), 1);
    EXPECT_EQ(s.addEdge(edge("zerg1", "A1", 10.0, 1.5), &error), 0);  // the same read delivered again
    ASSERT_TRUE(s.addAlignment("zerg1", {1.0, 2.0, 0.5}, 13.0, &error));
    ASSERT_TRUE(s.addAlignment("zerg1", {1.5, 2.0, 0.25}, 14.0, &error));  // the later one counts
    s.queueOdometry("zerg1", 10.0, {0.0, 0.0, 0.0});
    s.queueOdometry("zerg1", 10.1, {0.05, 0.0, 0.01});
    s.queueOdometry("zerg1", 10.1, {9.0, 9.0, 9.0});  // a repeated stamp is kept once (the first)
    ASSERT_TRUE(s.flushOdometry(&error)) << error;
    s.queueOdometry("responder1", 11.0, {1.0, 2.0, 3.0});  // written by the destructor's flush
    StoredVertex v;
    v.uid = "A1", v.agent = "zerg1", v.t = 10.0, v.pose = {4.0, 5.0, 0.5};
    ASSERT_TRUE(s.saveSolution(3.0, {v, v}, 12.0, &error)) << error;
    v.pose = {4.5, 5.0, 0.5};
    ASSERT_TRUE(s.saveSolution(2.5, {v}, 12.5, &error)) << error;
  }
  StationStore s;
  std::string error;
  ASSERT_TRUE(s.open(path, &error)) << error;
  StationSnapshot snap;
  ASSERT_TRUE(s.load(&snap, &error)) << error;
  ASSERT_EQ(snap.edges.size(), 3u);
  EXPECT_EQ(snap.edges[0].agent, "zerg1");
  EXPECT_EQ(snap.edges[1].agent, "responder1");
  EXPECT_EQ(snap.edges[2].to_uid, "A2");
  EXPECT_EQ(snap.edges[0].displacement, Eigen::Vector3d(1.5, 0.25, -0.125));
  EXPECT_DOUBLE_EQ(snap.edges[0].covariance(2, 2), 1.0 / 3.0);  // 17 digits: bit for bit
  EXPECT_DOUBLE_EQ(snap.edges[0].covariance(0, 1), 0.001);
  EXPECT_EQ(snap.edges[0].counter, 7u);
  ASSERT_EQ(snap.starts.count("zerg1"), 1u);
  EXPECT_EQ(snap.starts["zerg1"], Eigen::Vector3d(1.5, 2.0, 0.25));
  ASSERT_EQ(snap.odometry["zerg1"].size(), 2u);
  EXPECT_DOUBLE_EQ(snap.odometry["zerg1"][1].second.x(), 0.05);
  ASSERT_EQ(snap.odometry["responder1"].size(), 1u);
  EXPECT_TRUE(snap.have_solution);
  EXPECT_DOUBLE_EQ(snap.chi2, 2.5);
  ASSERT_EQ(snap.vertices.size(), 1u);
  EXPECT_DOUBLE_EQ(snap.vertices[0].pose.x(), 4.5);
}

TEST(StationStore, SharesTheFileAndRefusesANewerSchema) {
  const std::string path = tempPath("station_store_version");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  // Another component's tables and version in the same file (as the command post's).
  ASSERT_EQ(sqlite3_exec(db,
                         "CREATE TABLE schema_versions(component TEXT PRIMARY KEY, version INTEGER NOT NULL);"
                         "INSERT INTO schema_versions VALUES('command_post', 1); CREATE TABLE batches(id TEXT);",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  {
    StationStore s;
    std::string error;
    ASSERT_TRUE(s.open(path, &error)) << error;
    EXPECT_EQ(s.addEdge(edge("zerg1", "A1", 1.0, 1.0), &error), 1);
  }
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM schema_versions;", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), 2);  // the command post's and the station's
  sqlite3_finalize(st);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE schema_versions SET version = 9 WHERE component = 'rfid_slam_station';", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  StationStore s;
  std::string error;
  EXPECT_FALSE(s.open(path, &error));
  EXPECT_NE(error.find("newer"), std::string::npos) << error;
  StationStore bad;
  EXPECT_FALSE(bad.open("/nonexistent/dir/mission.db", &error));
  EXPECT_FALSE(bad.isOpen());
  EXPECT_EQ(bad.addEdge(edge("zerg1", "A1", 1.0, 1.0), &error), -1);
}
