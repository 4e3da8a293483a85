// The visited-pose memory on tags: discretisation, saturation, merging, the byte layout and bad memories.
#include <gtest/gtest.h>

#include "rescue_explore/pose_memory.h"

using namespace rescue_explore;

TEST(PoseMemory, VisitsInTheTagsNorthAlignedCells) {
  PoseMemory m;
  const Eigen::Vector2d tag(10.0, -3.0);
  EXPECT_TRUE(m.addVisit(tag, {11.0, -3.0}));   // 1 m east: cell (2, 0)
  EXPECT_TRUE(m.addVisit(tag, {11.2, -3.1}));   // rounds to (2, 0) as well
  EXPECT_TRUE(m.addVisit(tag, {10.0, -7.0}));   // 4 m south: (0, -8), on the radius
  EXPECT_FALSE(m.addVisit(tag, {14.1, -3.0}));  // beyond 4 m
  EXPECT_FALSE(m.addVisit(tag, {std::nan(""), 0.0}));
  EXPECT_EQ(m.count(2, 0), 2);
  EXPECT_EQ(m.count(0, -8), 1);
  EXPECT_EQ(m.size(), 2);
  const auto poses = m.visitedPoses(tag);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_NEAR(poses[0].position.y(), -7.0, 1e-12);
  for (int k = 0; k < 100; ++k) m.addVisit(tag, {11.0, -3.0});
  EXPECT_EQ(m.count(2, 0), kPoseMemoryMaxCount);  // saturates
  PoseMemory other;
  other.addVisit(tag, {10.0, -7.0});
  other.addVisit(tag, {9.0, -2.0});
  EXPECT_TRUE(m.merge(other));
  EXPECT_EQ(m.count(0, -8), 2);
  EXPECT_EQ(m.count(-2, 2), 1);
  PoseMemoryOptions coarse;
  coarse.resolution = 1.0;
  EXPECT_FALSE(m.merge(PoseMemory(coarse)));
}

TEST(PoseMemory, RoundTripThroughTheLayout) {
  PoseMemory m;
  for (int dx = -8; dx <= 8; dx += 4)
    for (int dy = -8; dy <= 8; dy += 4)
      for (int c = 0; c <= (dx + 8) / 4; ++c) m.addVisit({0, 0}, {dx * 0.5, dy * 0.5 * 0.99});
  EXPECT_EQ(PoseMemory::capacity(256), 124);
  const auto bytes = m.encode(256);
  ASSERT_EQ(bytes.size(), size_t(kPoseMemoryHeaderBytes + kPoseMemoryEntryBytes * m.size()));
  EXPECT_EQ(bytes[0], 'R');
  EXPECT_EQ(bytes[4], 50);  // 0.5 m in cm
  std::string error;
  const auto back = PoseMemory::decode(bytes, &error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ(back->cells(), m.cells());
  // Hand-checked entry: (dx, dy, count) = (-1, 2, 5) -> 0b11111 00010 000101 = 0xF885.
  PoseMemory one;
  for (int k = 0; k < 5; ++k) one.addVisit({0, 0}, {-0.5, 1.0});
  const auto b1 = one.encode(64);
  ASSERT_EQ(b1.size(), 10u);
  EXPECT_EQ(b1[8], 0xF8);
  EXPECT_EQ(b1[9], 0x85);
}

TEST(PoseMemory, AFullTagKeepsTheMostVisited) {
  PoseMemory m;
  m.addVisit({0, 0}, {1.0, 0.0});
  m.addVisit({0, 0}, {1.0, 0.0});
  m.addVisit({0, 0}, {-1.0, 0.0});
  m.addVisit({0, 0}, {0.5, 0.0});
  int dropped = 0;
  const auto bytes = m.encode(kPoseMemoryHeaderBytes + 2 * kPoseMemoryEntryBytes, &dropped);
  EXPECT_EQ(dropped, 1);
  const auto back = PoseMemory::decode(bytes, nullptr);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->count(2, 0), 2);  // the most visited
  EXPECT_EQ(back->count(1, 0), 1);  // of the two single visits, the nearer one
  EXPECT_EQ(back->count(-2, 0), 0);
  EXPECT_THROW(m.encode(4), std::invalid_argument);
}

TEST(PoseMemory, CorruptForeignAndBlankMemories) {
  PoseMemory m;
  m.addVisit({0, 0}, {1.0, 1.0});
  auto bytes = m.encode(64);
  std::string error;
  auto flipped = bytes;
  flipped[9] ^= 0x01;
  EXPECT_FALSE(PoseMemory::decode(flipped, &error));
  EXPECT_EQ(error, "pose-memory CRC mismatch");
  auto foreign = bytes;
  foreign[0] = 'R';
  foreign[1] = 'D';  // a DRFID image
  EXPECT_FALSE(PoseMemory::decode(foreign, &error));
  EXPECT_NE(error.find("magic"), std::string::npos);
  auto version = bytes;
  version[2] = 7;
  EXPECT_FALSE(PoseMemory::decode(version, &error));
  auto count = bytes;
  count[3] = 200;
  EXPECT_FALSE(PoseMemory::decode(count, &error));
  EXPECT_FALSE(PoseMemory::decode({1, 2, 3}, &error));
  const auto blank = PoseMemory::decode(std::vector<uint8_t>(64, 0xFF), &error);
  ASSERT_TRUE(blank);
  EXPECT_EQ(blank->size(), 0);
  // Padding after the section (the rest of a tag's memory) is ignored.
  bytes.resize(64, 0);
  EXPECT_TRUE(PoseMemory::decode(bytes, &error));
}
