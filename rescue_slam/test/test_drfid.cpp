// DRFID-SLAM tag memory and Algorithm 2: encode/decode round trip, every single-bit corruption caught by the CRC,
// foreign and blank tags, a fuzz run of the decoder, capacity handling, and the no-double-counting property under
// random visit orders.
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "rescue_slam/drfid.h"

using namespace rescue_slam;

namespace {
DrfidEntry entry(uint32_t from, uint32_t to, uint8_t c, double x) {
  DrfidEntry e;
  e.from = from, e.to = to, e.counter = c;
  e.d = Eigen::Vector3d(x, -1.25, 0.5);
  e.covariance << 0.04, 0.001, 0.0, 0.001, 0.09, 0.002, 0.0, 0.002, 0.01;
  return e;
}
}  // namespace

TEST(Drfid, HalfFloatAndCrcVectors) {
  EXPECT_EQ(floatToHalf(1.0f), 0x3C00);
  EXPECT_EQ(floatToHalf(-2.0f), 0xC000);
  EXPECT_EQ(floatToHalf(0.0f), 0x0000);
  EXPECT_FLOAT_EQ(halfToFloat(0x3555), 0.333251953125f);
  EXPECT_NEAR(halfToFloat(floatToHalf(0.0123f)), 0.0123f, 1e-5);
  // CRC-16/CCITT-FALSE check value of "123456789".
  const uint8_t s[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc16Ccitt(s, 9), 0x29B1);
  // FNV-1a of the bytes E0 07 00 00 02 63 A0 01 (by hand with Python), top bit cleared; case does not matter.
  EXPECT_EQ(drfidKey("E00700000263A001"), 0x135DEA6Cu);  // top bit already clear
  EXPECT_EQ(drfidKey("e00700000263a001"), drfidKey("E00700000263A001"));
  // The simulator's UIDs of two agents' first tags share their low 32 bits, not their key.
  EXPECT_NE(drfidKey("E007000100000001"), drfidKey("E007000300000001"));
  EXPECT_TRUE(drfidIsStart(drfidKey("start/zerg1")));
  EXPECT_FALSE(drfidIsStart(drfidKey("E007000100000001")));
}

TEST(Drfid, ImagesWrittenByTheFirstEncoderStillDecode) {
  // 100 bytes written by the hand-written CRC and half-float code of the first release (a tag in the field keeps
  // them): three entries, the second propagated, counter 5.
  const std::vector<uint8_t> old = {
      0x52, 0x44, 0x01, 0x03, 0x05, 0x00, 0x9B, 0x0A, 0xB1, 0x31, 0x05, 0x00, 0x00, 0x00, 0xF8, 0xF0, 0xA1,
      0xA2, 0xF4, 0xE7, 0x9B, 0x0A, 0xB1, 0x31, 0x00, 0xCE, 0xFF, 0x06, 0xFF, 0x48, 0xF4, 0x4C, 0x22, 0x14,
      0x0D, 0x8E, 0x8A, 0xD6, 0x29, 0x47, 0x03, 0x0A, 0x20, 0x7B, 0x73, 0xB0, 0x51, 0x9B, 0x0A, 0xB1, 0x31,
      0x01, 0x49, 0x00, 0x4C, 0xFF, 0x1A, 0xF9, 0xB5, 0x25, 0x14, 0x0D, 0x8E, 0x8A, 0xD6, 0x29, 0x47, 0x03,
      0x0A, 0x20, 0x0E, 0x75, 0xB0, 0x52, 0x9B, 0x0A, 0xB1, 0x31, 0x02, 0xC4, 0x00, 0x92, 0xFF, 0xEC, 0xFD,
      0x22, 0x28, 0x14, 0x0D, 0x8E, 0x8A, 0xD6, 0x29, 0x47, 0x03, 0x0A, 0x20, 0x00, 0x00, 0x00};
  std::string err;
  const auto img = decodeDrfid(old, drfidKey("E0070000000000A1"), &err);
  ASSERT_TRUE(img) << err;
  EXPECT_EQ(img->counter, 5);
  ASSERT_EQ(img->entries.size(), 3u);
  EXPECT_EQ(img->managed, (std::vector<bool>{true, false, true}));
  EXPECT_EQ(img->entries[0].from, drfidKey("start/zerg1"));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(img->entries[i].d.x(), 1.23 * i - 0.5, 0.005);
    EXPECT_NEAR(img->entries[i].d.y(), -2.5 + 0.7 * i, 0.005);
    EXPECT_NEAR(img->entries[i].d.z(), 0.1234 * i - 0.3, 5e-5);
    EXPECT_NEAR(img->entries[i].covariance(0, 0), 0.0123 + 0.01 * i, 2e-5);
    EXPECT_NEAR(img->entries[i].covariance(1, 1), 0.0456, 2e-5);
    EXPECT_NEAR(img->entries[i].covariance(0, 2), -0.0002, 1e-6);
  }
  // Written again by today's code: the same bytes (the values chosen round the same either way).
  EXPECT_EQ(encodeDrfid(*img, 100), old);
}

TEST(Drfid, RoundTripWithinQuantisation) {
  DrfidTagImage img;
  img.tag = 0xA001;
  img.counter = 7;
  for (int i = 0; i < 5; ++i) {
    img.entries.push_back(entry(0x100 + i, 0xA001, static_cast<uint8_t>(i), 0.37 * i));
    img.managed.push_back(i % 2 == 0);
  }
  const auto bytes = encodeDrfid(img, 256);
  ASSERT_EQ(bytes.size(), 256u);
  EXPECT_EQ(drfidCapacity(256), 8);  // (256 - 16) / 27
  std::string err;
  const auto back = decodeDrfid(bytes, 0xA001, &err);
  ASSERT_TRUE(back) << err;
  EXPECT_EQ(back->counter, 7);
  ASSERT_EQ(back->entries.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(back->entries[i].key(), img.entries[i].key());
    EXPECT_EQ(back->managed[i], img.managed[i]);
    EXPECT_NEAR(back->entries[i].d.x(), img.entries[i].d.x(), 0.005);                    // cm
    EXPECT_NEAR(back->entries[i].d.z(), img.entries[i].d.z(), 5e-5);                     // 1e-4 rad
    EXPECT_TRUE(back->entries[i].covariance.isApprox(img.entries[i].covariance, 2e-3));  // half floats
  }
}

TEST(Drfid, EveryBitFlipIsCaughtAndForeignOrBlankTagsAreTold) {
  DrfidTagImage img;
  img.tag = 0xBEEF;
  img.entries = {entry(1, 0xBEEF, 0, 1.0), entry(2, 0xBEEF, 1, 2.0)};
  img.managed = {true, true};
  const auto bytes = encodeDrfid(img, 256);
  const size_t used = kDrfidHeaderBytes + 2 * kDrfidEntryBytes;
  for (size_t i = 0; i < used; ++i)
    for (int bit = 0; bit < 8; ++bit) {
      auto b = bytes;
      b[i] ^= static_cast<uint8_t>(1 << bit);
      EXPECT_FALSE(decodeDrfid(b, 0xBEEF, nullptr)) << "byte " << i << " bit " << bit;
    }
  std::string err;
  EXPECT_FALSE(decodeDrfid(bytes, 0xCAFE, &err));
  EXPECT_NE(err.find("foreign"), std::string::npos);
  const auto blank = decodeDrfid(std::vector<uint8_t>(256, 0), 0xCAFE, &err);
  ASSERT_TRUE(blank);
  EXPECT_TRUE(blank->entries.empty());
  EXPECT_FALSE(decodeDrfid(std::vector<uint8_t>(8, 1), 0xCAFE, &err));  // truncated
}

TEST(Drfid, FuzzedMemoryNeverCrashesAndIsAlmostNeverAccepted) {
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 300);
  int accepted = 0;
  for (int k = 0; k < 20000; ++k) {
    std::vector<uint8_t> b(len(rng));
    for (auto& x : b) x = static_cast<uint8_t>(byte(rng));
    if (k % 3 == 0 && b.size() >= 3) b[0] = 'R', b[1] = 'D', b[2] = kDrfidVersion;  // get past the magic
    accepted += static_cast<bool>(decodeDrfid(b, 0x1234, nullptr));
  }
  EXPECT_EQ(accepted, 0);
}

TEST(Drfid, FullTagKeepsManagedEntriesAndDropsOldestPropagated) {
  const int cap = drfidCapacity(100);  // 3 entries
  ASSERT_EQ(cap, 3);
  DrfidTagImage tag;
  tag.tag = 9;
  DrfidGraph agent;
  for (int i = 0; i < 4; ++i) agent.add(entry(100 + i, 200 + i, 0, i));  // what the agent carries
  drfidVisit(&tag, 1, Eigen::Vector3d(1, 0, 0), Eigen::Matrix3d::Identity(), &agent, cap);
  ASSERT_EQ(tag.entries.size(), 3u);
  EXPECT_TRUE(tag.managed[0]);
  EXPECT_EQ(tag.entries[0].key(), std::make_tuple(1u, 9u, uint8_t(0)));
  EXPECT_EQ(tag.counter, 1);
  // Two more agents arrive: managed entries accumulate, propagated ones make room.
  DrfidGraph other;
  drfidVisit(&tag, 2, Eigen::Vector3d(2, 0, 0), Eigen::Matrix3d::Identity(), &other, cap);
  drfidVisit(&tag, 3, Eigen::Vector3d(3, 0, 0), Eigen::Matrix3d::Identity(), &other, cap);
  int managed = 0;
  for (size_t i = 0; i < tag.entries.size(); ++i) managed += tag.managed[i];
  EXPECT_EQ(managed, 3);
  EXPECT_EQ(tag.counter, 3);
}

TEST(Drfid, NothingIsCountedTwiceWhateverTheVisitOrder) {
  // Five agents walk random routes over six tags, in random interleavings; unbounded memory (virtual tags). Every
  // estimate is one managed write; however entries travel, each agent's graph must hold each key at most once, and
  // the union of everything must equal the set of managed writes.
  std::mt19937 rng(23);
  for (int trial = 0; trial < 50; ++trial) {
    std::map<uint32_t, DrfidTagImage> tags;
    for (uint32_t t = 1; t <= 6; ++t) tags[t].tag = t;
    std::vector<DrfidGraph> agents(5);
    std::vector<uint32_t> at(5, 0);
    std::set<std::tuple<uint32_t, uint32_t, uint8_t>> written;
    std::uniform_int_distribution<int> pick_agent(0, 4), pick_tag(1, 6);
    for (int step = 0; step < 60; ++step) {
      const int a = pick_agent(rng);
      const uint32_t k = static_cast<uint32_t>(pick_tag(rng));
      if (k == at[a]) continue;
      written.insert({at[a], k, tags[k].counter});
      drfidVisit(&tags[k], at[a], Eigen::Vector3d(1, 0, 0), Eigen::Matrix3d::Identity(), &agents[a], 1000);
      at[a] = k;
    }
    std::set<std::tuple<uint32_t, uint32_t, uint8_t>> seen;
    for (const auto& g : agents) {
      std::set<std::tuple<uint32_t, uint32_t, uint8_t>> mine;
      for (const auto& e : g.entries()) {
        EXPECT_TRUE(mine.insert(e.key()).second) << "an agent holds an estimate twice";
        seen.insert(e.key());
      }
    }
    for (const auto& kv : tags) {
      std::set<std::tuple<uint32_t, uint32_t, uint8_t>> mine;
      for (const auto& e : kv.second.entries) {
        EXPECT_TRUE(mine.insert(e.key()).second) << "a tag holds an estimate twice";
        seen.insert(e.key());
      }
    }
    EXPECT_EQ(seen, written);
  }
}

TEST(Drfid, NorthAlignRotatesDisplacementAndCovariance) {
  Eigen::Matrix3d cov = Eigen::Vector3d(0.04, 0.01, 0.001).asDiagonal();
  Eigen::Vector3d d_map;
  Eigen::Matrix3d cov_map;
  // Heading north (pi/2): one metre ahead in the agent's frame is one metre north (+y) in the map.
  northAlign(M_PI / 2, Eigen::Vector3d(1.0, 0.0, 0.3), cov, &d_map, &cov_map);
  EXPECT_NEAR(d_map.x(), 0.0, 1e-12);
  EXPECT_NEAR(d_map.y(), 1.0, 1e-12);
  EXPECT_NEAR(d_map.z(), 0.3, 1e-12);       // the heading change stays
  EXPECT_NEAR(cov_map(0, 0), 0.01, 1e-12);  // the along-track variance now lies along y
  EXPECT_NEAR(cov_map(1, 1), 0.04, 1e-12);
  EXPECT_NEAR(cov_map(2, 2), 0.001, 1e-12);
}

TEST(Drfid, LocalCorrectionFusesEntriesOfSeveralAgents) {
  const uint32_t start_a = 0xE0000001u, start_b = 0xE0000002u, t1 = 0xA1, t2 = 0xA2, lone = 0xB1, lone2 = 0xB2;
  auto e = [](uint32_t from, uint32_t to, uint8_t c, double x, double y, double var) {
    DrfidEntry r;
    r.from = from, r.to = to, r.counter = c;
    r.d = Eigen::Vector3d(x, y, 0.0);
    r.covariance = Eigen::Vector3d(var, var, 1e-4).asDiagonal();
    return r;
  };
  DrfidGraph g;
  g.add(e(start_a, t1, 0, 0.0, 1.0, 0.01));   // A: start -> t1, one metre north
  g.add(e(t1, t2, 0, 1.0, 0.0, 0.01));        // A: t1 -> t2, 1.0 m east
  g.add(e(start_b, t2, 1, -2.0, 0.0, 0.01));  // B came from elsewhere (its start is free)
  g.add(e(t1, t2, 2, 1.3, 0.0, 0.02));        // B also measured t1 -> t2: 1.3 m with twice the variance
  g.add(e(lone, lone2, 0, 1.0, 0.0, 0.01));   // not connected to A's start
  const auto p = drfidCorrectPositions(g, start_a, Eigen::Vector2d(5.0, 5.0));
  ASSERT_TRUE(p.count(t1) && p.count(t2) && p.count(start_b));
  EXPECT_FALSE(p.count(lone)) << "a vertex not connected to the anchor cannot be placed";
  EXPECT_NEAR(p.at(start_a).x(), 5.0, 1e-9);
  EXPECT_NEAR(p.at(t1).x(), 5.0, 1e-4);
  EXPECT_NEAR(p.at(t1).y(), 6.0, 1e-4);
  // t1 -> t2 fused from 1.0 (var 0.01) and 1.3 (var 0.02): (1.0 / 0.01 + 1.3 / 0.02) / (1 / 0.01 + 1 / 0.02) = 1.1.
  EXPECT_NEAR(p.at(t2).x(), 6.1, 1e-4);
  EXPECT_NEAR(p.at(t2).y(), 6.0, 1e-4);
  EXPECT_NEAR(p.at(start_b).x(), 8.1, 1e-4);
}
