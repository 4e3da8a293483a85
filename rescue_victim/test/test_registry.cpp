#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include <sqlite3.h>

#include "rescue_victim/registry.h"

using namespace rescue_victim;

namespace {
VictimDetection detection(const std::string& agent, uint32_t id, double x, double y, const std::string& tag = "",
                          double tx = 0, double ty = 0, double confidence = 0.8) {
  VictimDetection d;
  d.agent = agent, d.report_id = id, d.stamp = 10.0 + id;
  d.position = {x, y};
  d.tag_uid = tag;
  d.tag_position = {tx, ty};
  d.tag_offset = d.position - d.tag_position;
  d.confidence = confidence;
  d.color = cv::Mat(8, 8, CV_8UC3, cv::Scalar(10, 20, 30 + id));
  return d;
}
}  // namespace

TEST(Registry, DetectionsClusterIntoVictimsAndFollowTheCorrectedTag) {
  VictimRegistry r;
  const uint32_t a = r.add(detection("zerg1", 1, 5.0, 5.0, "E0A1", 4.0, 5.0));
  const uint32_t b = r.add(detection("zerg2", 7, 5.4, 5.3, "E0A1", 4.2, 5.1, 0.9));  // the same victim
  const uint32_t c = r.add(detection("zerg1", 2, 9.0, 1.0));                         // another, no tag yet
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  ASSERT_EQ(r.victims().size(), 2u);
  const Victim* v = r.find(a);
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->agents(), (std::vector<std::string>{"zerg1", "zerg2"}));
  EXPECT_NEAR(v->confidence, 0.9, 1e-12);
  EXPECT_EQ(v->best, 1u);
  EXPECT_NEAR(v->position.x(), 5.2, 1e-9);
  // RFID-SLAM moves the tag by (+1, -0.5): the victim moves with it, the robot's own estimate stays.
  r.setTagPositions({{"E0A1", Eigen::Vector2d(5.0, 4.5)}});
  v = r.find(a);
  // Offsets (1, 0) and (1.2, 0.2) from the tag: corrected = (6, 4.5) and (6.2, 4.7), mean (6.1, 4.6).
  EXPECT_NEAR(v->corrected.x(), 6.1, 1e-9);
  EXPECT_NEAR(v->corrected.y(), 4.6, 1e-9);
  EXPECT_NEAR(v->position.x(), 5.2, 1e-9);
  EXPECT_NEAR(r.find(c)->corrected.x(), 9.0, 1e-9);  // no tag: its own estimate
  std::string error;
  EXPECT_EQ(r.add(detection("zerg1", 3, NAN, 1.0), &error), 0u);
  EXPECT_NE(error.find("no finite position"), std::string::npos);
  EXPECT_EQ(r.victims().size(), 2u);
}

TEST(Registry, ReviewsAndUnknownIds) {
  VictimRegistry r;
  const uint32_t a = r.add(detection("zerg1", 1, 1.0, 1.0));
  std::string error;
  EXPECT_TRUE(r.review(a, VICTIM_CONFIRMED, "breathing", &error));
  EXPECT_EQ(r.find(a)->state, VICTIM_CONFIRMED);
  EXPECT_EQ(r.find(a)->note, "breathing");
  EXPECT_FALSE(r.review(99, VICTIM_DISCARDED, "", &error));
  EXPECT_NE(error.find("no victim with id 99"), std::string::npos);
  EXPECT_FALSE(r.review(a, 7, "", &error));
  EXPECT_NE(error.find("CONFIRM (1) or DISCARD (2)"), std::string::npos);
  EXPECT_EQ(r.find(a)->state, VICTIM_CONFIRMED);
}

TEST(Store, ARestartLosesNothing) {
  const std::string path = ::testing::TempDir() + "victims_test.db";
  std::remove(path.c_str());
  uint32_t a = 0;
  {
    VictimRegistry r;
    VictimStore s;
    std::string error;
    ASSERT_TRUE(s.open(path, &r, &error)) << error;
    a = r.add(detection("zerg1", 1, 5.0, 5.0, "E0A1", 4.0, 5.0));
    ASSERT_TRUE(s.saveDetection(a, r.find(a)->detections.back(), &error)) << error;
    const uint32_t b = r.add(detection("lurker1", 4, 2.0, 8.0));
    ASSERT_TRUE(s.saveDetection(b, r.find(b)->detections.back(), &error)) << error;
    ASSERT_TRUE(r.review(b, VICTIM_DISCARDED, "a poster", &error));
    ASSERT_TRUE(s.saveReview(*r.find(b), 50.0, &error)) << error;
  }
  VictimRegistry r;
  VictimStore s;
  std::string error;
  ASSERT_TRUE(s.open(path, &r, &error)) << error;
  ASSERT_EQ(r.victims().size(), 2u);
  const Victim* v = r.find(a);
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->detections[0].tag_uid, "E0A1");
  EXPECT_NEAR(v->detections[0].tag_offset.x(), 1.0, 1e-12);
  ASSERT_FALSE(v->detections[0].color.empty());  // the crop survived as PNG
  EXPECT_EQ(v->detections[0].color.at<cv::Vec3b>(0, 0)[2], 31);
  EXPECT_EQ(r.find(a + 1)->state, VICTIM_DISCARDED);
  EXPECT_EQ(r.find(a + 1)->note, "a poster");
  // New victims continue the ids.
  EXPECT_EQ(r.add(detection("zerg2", 9, 20.0, 20.0)), a + 2);
}

TEST(Store, NotADatabaseIsRefusedAndTheRegistryStaysInMemory) {
  const std::string path = ::testing::TempDir() + "not_a_db.db";
  std::ofstream(path) << "this is not sqlite, just text that is long enough to fill a header page of a database";
  VictimRegistry r;
  VictimStore s;
  std::string error;
  EXPECT_FALSE(s.open(path, &r, &error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_FALSE(s.isOpen());
  EXPECT_FALSE(s.saveDetection(1, detection("zerg1", 1, 0, 0), &error));
  EXPECT_EQ(r.add(detection("zerg1", 1, 0, 0)), 1u);
}

TEST(Trajectory, InterpolatesPositionAndYawTheShortWayRound) {
  Trajectory t;
  t.stamps = {0.0, 1.0, 2.0};
  t.poses = {Eigen::Vector3d(0, 0, 3.0), Eigen::Vector3d(2, 0, -3.0), Eigen::Vector3d(2, 2, -3.0)};
  Eigen::Vector3d p;
  ASSERT_TRUE(t.at(0.5, 0.5, &p));
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  // From 3.0 to -3.0 rad the short way passes through pi (0.283 rad of turn), not through 0.
  EXPECT_NEAR(std::abs(p.z()), M_PI, 1e-9);
  ASSERT_TRUE(t.at(2.4, 0.5, &p));  // past the end within the tolerance: the last pose
  EXPECT_NEAR(p.y(), 2.0, 1e-12);
  EXPECT_FALSE(t.at(2.6, 0.5, &p));
  EXPECT_FALSE(t.at(-0.6, 0.5, &p));
  EXPECT_FALSE(Trajectory().at(0.0, 0.5, &p));
}

TEST(Registry, DetectionsFollowTheCorrectedTrajectoryInPositionAndHeading) {
  VictimRegistry r;
  // The robot believed it was at (5, 5) heading east and saw the victim 2 m ahead, 0.5 m to the left.
  VictimDetection d = detection("zerg1", 1, 7.0, 5.5, "E0A1", 4.0, 5.0);
  d.stamp = 20.0;
  d.in_robot = {2.0, 0.5};
  const uint32_t a = r.add(d);
  EXPECT_NEAR(r.find(a)->corrected.x(), 7.0, 1e-9);  // no trajectory yet: the tag's shift (none yet)
  EXPECT_EQ(r.find(a)->on_trajectory, 0u);
  // RFID-SLAM: at t = 20 the robot was at (6, 4) heading north. Ahead 2 m, left 0.5 m -> (5.5, 6).
  Trajectory t;
  t.stamps = {19.0, 21.0};
  t.poses = {Eigen::Vector3d(6.0, 3.0, M_PI / 2), Eigen::Vector3d(6.0, 5.0, M_PI / 2)};
  r.setTrajectory("zerg1", t);
  const Victim* v = r.find(a);
  EXPECT_EQ(v->on_trajectory, 1u);
  EXPECT_NEAR(v->corrected.x(), 5.5, 1e-9);
  EXPECT_NEAR(v->corrected.y(), 6.0, 1e-9);
  EXPECT_NEAR(v->position.x(), 7.0, 1e-9);  // the robot's own estimate is kept as it was
  // Another agent's trajectory does not move it; a tag correction does not either while the trajectory covers it.
  r.setTrajectory("zerg2", Trajectory{{0.0, 100.0}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}});
  r.setTagPositions({{"E0A1", Eigen::Vector2d(0.0, 0.0)}});
  EXPECT_NEAR(r.find(a)->corrected.y(), 6.0, 1e-9);
  // A detection the trajectory does not cover (later than its end) falls back to its tag.
  VictimDetection late = detection("zerg1", 2, 20.0, 20.0, "E0A1", 19.0, 20.0);
  late.stamp = 30.0;
  late.in_robot = {1.0, 0.0};
  const uint32_t b = r.add(late);
  EXPECT_NEAR(r.find(b)->corrected.x(), 1.0, 1e-9);  // tag now at (0, 0) + offset (1, 0)
  EXPECT_EQ(r.find(b)->on_trajectory, 0u);
  VictimDetection bad = detection("zerg1", 3, 1.0, 1.0);
  bad.in_robot = {INFINITY, 0.0};
  EXPECT_EQ(r.add(bad), 0u);
}

TEST(Store, ASchemaOneDatabaseIsMigratedAndKeepsItsDetections) {
  const std::string path = ::testing::TempDir() + "victims_v1.db";
  std::remove(path.c_str());
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db,
                           "CREATE TABLE schema_version(version INTEGER NOT NULL); INSERT INTO schema_version "
                           "VALUES(1); CREATE TABLE victims(id INTEGER PRIMARY KEY, state INTEGER NOT NULL, note "
                           "TEXT); CREATE TABLE detections(victim_id INTEGER NOT NULL, agent TEXT, report_id INTEGER,"
                           " stamp REAL, x REAL, y REAL, tag_uid TEXT, ox REAL, oy REAL, tx REAL, ty REAL, confidence "
                           "REAL, color BLOB, thermal BLOB); INSERT INTO victims VALUES(4, 1, 'seen'); INSERT INTO "
                           "detections VALUES(4, 'zerg1', 2, 12.0, 3.0, 4.0, 'E0A1', 1.0, 0.0, 2.0, 4.0, 0.7, NULL, "
                           "NULL);",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(db);
  }
  uint32_t b = 0;
  {
    VictimRegistry r;
    VictimStore s;
    std::string error;
    ASSERT_TRUE(s.open(path, &r, &error)) << error;
    ASSERT_EQ(r.victims().size(), 1u);
    const Victim* v = r.find(4);
    ASSERT_NE(v, nullptr);
    EXPECT_EQ(v->state, VICTIM_CONFIRMED);
    EXPECT_FALSE(v->detections[0].in_robot.allFinite());  // schema 1 knew no robot pose
    VictimDetection d = detection("zerg2", 5, 30.0, 30.0);
    d.in_robot = {1.5, -0.25};
    b = r.add(d);
    ASSERT_TRUE(s.saveDetection(b, r.find(b)->detections.back(), &error)) << error;
  }
  VictimRegistry r;
  VictimStore s;
  std::string error;
  ASSERT_TRUE(s.open(path, &r, &error)) << error;
  ASSERT_EQ(r.victims().size(), 2u);
  EXPECT_NEAR(r.find(b)->detections[0].in_robot.y(), -0.25, 1e-12);
  EXPECT_FALSE(r.find(4)->detections[0].in_robot.allFinite());
  // Schema 3: the confirmed victim's review is in the history (its time unknown), a new review adds a row.
  std::vector<VictimReview> h = s.reviews(4);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0].state, VICTIM_CONFIRMED);
  EXPECT_EQ(h[0].note, "seen");
  EXPECT_TRUE(std::isnan(h[0].t));
  ASSERT_TRUE(r.review(4, 2, "a mannequin", &error)) << error;
  ASSERT_TRUE(s.saveReview(*r.find(4), 99.5, &error)) << error;
  h = s.reviews(4);
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[1].state, VICTIM_DISCARDED);
  EXPECT_DOUBLE_EQ(h[1].t, 99.5);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "SELECT version FROM schema_versions WHERE component = 'victim_registry';", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), kVictimStoreSchemaVersion);
  sqlite3_finalize(st);
  // The old version table is gone (moved into schema_versions).
  EXPECT_NE(sqlite3_prepare_v2(db, "SELECT version FROM schema_version;", -1, &st, nullptr), SQLITE_OK);
  sqlite3_finalize(st);
  sqlite3_close(db);
}
