#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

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
    ASSERT_TRUE(s.saveReview(*r.find(b), &error)) << error;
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
