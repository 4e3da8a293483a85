// Xbus: the four real MTData2 frames (MTi-630) parse with valid checksums and values checked by hand (gravity on z,
// a unit quaternion, Euler angles of a device lying nearly flat); extended length, corruption and garbage in a
// stream; the legacy MTData layouts of the MTi/MTx; the output configuration message.
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "rescue_drivers/xbus.h"

using namespace rescue_drivers::xbus;

namespace {
std::vector<std::vector<uint8_t>> realFrames() {
  std::ifstream f(std::string(TEST_DATA_DIR) + "/mtdata2_frames.hex");
  std::vector<std::vector<uint8_t>> out;
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream in(line);
    std::vector<uint8_t> b;
    unsigned v;
    while (in >> std::hex >> v) b.push_back(static_cast<uint8_t>(v));
    if (!b.empty()) out.push_back(b);
  }
  return out;
}
std::vector<Message> parse(const std::vector<uint8_t>& bytes, StreamParser* p) {
  p->feed(bytes.data(), bytes.size());
  std::vector<Message> out;
  Message m;
  while (p->next(&m)) out.push_back(m);
  return out;
}
}  // namespace

TEST(Xbus, RealMtData2Frames) {
  const auto frames = realFrames();
  ASSERT_EQ(frames.size(), 4u);
  std::vector<uint8_t> all;
  for (const auto& f : frames) all.insert(all.end(), f.begin(), f.end());
  StreamParser p;
  const auto msgs = parse(all, &p);
  ASSERT_EQ(msgs.size(), 4u);
  EXPECT_EQ(p.stats().bad_checksum, 0u);
  for (const auto& m : msgs) EXPECT_EQ(m.mid, MT_DATA2);
  Sample s;
  std::string err;
  // Frame 1: sample time, quaternion, rate of turn, acceleration, magnetic field, status.
  ASSERT_TRUE(decodeMtData2(msgs[0].payload, &s, &err)) << err;
  ASSERT_TRUE(s.has_quaternion && s.has_acceleration && s.has_rate_of_turn && s.has_magnetic && s.has_status);
  const double qn = std::sqrt(s.quaternion[0] * s.quaternion[0] + s.quaternion[1] * s.quaternion[1] +
                              s.quaternion[2] * s.quaternion[2] + s.quaternion[3] * s.quaternion[3]);
  EXPECT_NEAR(qn, 1.0, 1e-3);
  EXPECT_NEAR(s.acceleration[2], 9.86, 0.01);  // 0x411DC2CF
  EXPECT_NEAR(std::hypot(std::hypot(s.acceleration[0], s.acceleration[1]), s.acceleration[2]), 9.81, 0.1);
  EXPECT_EQ(s.sample_time_fine, 0x025335CBu);
  EXPECT_EQ(s.status, 3u);
  EXPECT_LT(std::abs(s.rate_of_turn[0]), 0.01);  // at rest
  // Frame 3: packet counter 9 and Euler angles (deg) of a device lying nearly flat.
  ASSERT_TRUE(decodeMtData2(msgs[2].payload, &s, &err)) << err;
  ASSERT_TRUE(s.has_counter && s.has_euler);
  EXPECT_EQ(s.counter, 9);
  EXPECT_NEAR(s.euler_deg[0], -1.4719, 1e-3);  // 0xBFBC67E0
  EXPECT_NEAR(s.euler_deg[1], 0.4369, 1e-3);   // 0x3EDFAE81
  EXPECT_NEAR(s.euler_deg[2], 5.1145, 1e-3);   // 0x40A3A9DF
  // Frame 4: a group this decoder does not know (0x8040, rate of turn HR) is skipped, not an error.
  ASSERT_TRUE(decodeMtData2(msgs[3].payload, &s, &err)) << err;
  EXPECT_EQ(s.unknown_groups, 1);
}

TEST(Xbus, CorruptionGarbageAndExtendedLength) {
  const auto frames = realFrames();
  std::vector<uint8_t> stream = {0x00, 0xFA, 0x13, 0xFA};  // garbage, including a lone preamble
  auto bad = frames[0];
  bad[20] ^= 0x10;
  stream.insert(stream.end(), bad.begin(), bad.end());
  stream.insert(stream.end(), frames[1].begin(), frames[1].end());
  Message big;
  big.mid = MT_DATA2;
  for (int i = 0; i < 100; ++i) {  // 100 packet counters: 500 bytes, the extended length form
    big.payload.insert(big.payload.end(), {0x10, 0x20, 0x02, static_cast<uint8_t>(i >> 8), static_cast<uint8_t>(i)});
  }
  const auto enc = encode(big);
  EXPECT_EQ(enc[3], 0xFF);
  stream.insert(stream.end(), enc.begin(), enc.end());
  StreamParser p;
  const auto msgs = parse(stream, &p);
  ASSERT_EQ(msgs.size(), 2u);
  EXPECT_EQ(msgs[0].payload, std::vector<uint8_t>(frames[1].begin() + 4, frames[1].end() - 1));
  EXPECT_EQ(msgs[1].payload.size(), 500u);
  EXPECT_GE(p.stats().bad_checksum, 1u);
  Sample s;
  std::string err;
  ASSERT_TRUE(decodeMtData2(msgs[1].payload, &s, &err));
  EXPECT_EQ(s.counter, 99);
  // A group that overruns its payload is an error, not a crash.
  std::vector<uint8_t> overrun = {0x20, 0x30, 0x0C, 0x00};
  EXPECT_FALSE(decodeMtData2(overrun, &s, &err));
}

TEST(Xbus, LegacyMtDataLayouts) {
  auto put = [](std::vector<uint8_t>* b, float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    for (int k = 3; k >= 0; --k) b->push_back(static_cast<uint8_t>(u >> (8 * k)));
  };
  // Calibrated data + Euler orientation + sample counter (mode 0x0006, settings 0x0005).
  std::vector<uint8_t> b;
  for (float v : {0.1f, -0.2f, 9.81f, 0.01f, 0.02f, -0.03f, 0.5f, 0.1f, -0.8f, 1.5f, -2.5f, 90.0f}) put(&b, v);
  b.push_back(0x01);
  b.push_back(0x02);
  Sample s;
  std::string err;
  ASSERT_TRUE(decodeMtData(b, 0x0006, 0x0005, &s, &err)) << err;
  EXPECT_NEAR(s.acceleration[2], 9.81, 1e-5);
  EXPECT_NEAR(s.rate_of_turn[2], -0.03, 1e-6);
  EXPECT_NEAR(s.euler_deg[2], 90.0, 1e-5);
  EXPECT_EQ(s.counter, 0x0102);
  EXPECT_FALSE(decodeMtData(b, 0x0006, 0x0001, &s, &err)) << "a quaternion layout does not fit these bytes";
  // Identity matrix orientation -> unit quaternion.
  std::vector<uint8_t> m;
  for (float v : {1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f}) put(&m, v);
  ASSERT_TRUE(decodeMtData(m, 0x0004, 0x0008, &s, &err)) << err;
  EXPECT_NEAR(s.quaternion[0], 1.0, 1e-9);
}

TEST(Xbus, OutputConfigurationMessage) {
  const auto m = outputConfiguration({{0x2010, 100}, {0x4020, 100}});
  const auto f = encode(m);
  const std::vector<uint8_t> want = {0xFA, 0xFF, 0xC0, 0x08, 0x20, 0x10, 0x00, 0x64, 0x40, 0x20, 0x00, 0x64};
  ASSERT_EQ(f.size(), want.size() + 1);
  EXPECT_TRUE(std::equal(want.begin(), want.end(), f.begin()));
  uint8_t sum = 0;
  for (size_t i = 1; i < f.size(); ++i) sum += f[i];
  EXPECT_EQ(sum, 0);
}

TEST(Xbus, EncodedSamplesDecodeBack) {
  Sample s;
  s.has_quaternion = s.has_acceleration = s.has_rate_of_turn = s.has_magnetic = s.has_counter = s.has_sample_time =
      true;
  s.quaternion = {0.9238795, 0.0, 0.0, 0.3826834};  // 45 deg about z
  s.acceleration = {0.1, -0.2, 9.81};
  s.rate_of_turn = {0.01, 0.02, -0.5};
  s.magnetic = {0.4, 0.1, -0.9};
  s.counter = 4242;
  s.sample_time_fine = 123456789;
  Sample back;
  std::string err;
  ASSERT_TRUE(decodeMtData2(encodeMtData2(s), &back, &err)) << err;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(back.quaternion[i], s.quaternion[i], 1e-6);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(back.acceleration[i], s.acceleration[i], 1e-6);
  EXPECT_NEAR(back.rate_of_turn[2], -0.5, 1e-6);
  EXPECT_EQ(back.counter, 4242);
  EXPECT_EQ(back.sample_time_fine, 123456789u);
  EXPECT_FALSE(back.has_euler);
}

TEST(Xbus, EulerAnglesAndQuaternionsByHand) {
  // Yaw 90 deg about z: q = (cos 45, 0, 0, sin 45).
  auto q = quaternionFromEuler({0.0, 0.0, 90.0});
  EXPECT_NEAR(q[0], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(q[3], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(q[1], 0.0, 1e-12);
  // Roll 30 deg: (cos 15, sin 15, 0, 0).
  q = quaternionFromEuler({30.0, 0.0, 0.0});
  EXPECT_NEAR(q[0], std::cos(15.0 * M_PI / 180.0), 1e-12);
  EXPECT_NEAR(q[1], std::sin(15.0 * M_PI / 180.0), 1e-12);
  // Round trip through a general attitude (pitch inside +-90 deg).
  const std::array<double, 3> e{12.5, -33.0, 171.0};
  const auto back = eulerFromQuaternion(quaternionFromEuler(e));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], e[i], 1e-9);
}

TEST(Xbus, LegacyMtDataEncodedByTheDeviceSideDecodesBack) {
  Sample s;
  s.quaternion = quaternionFromEuler({5.0, -3.0, 120.0});
  s.acceleration = {0.1, -0.2, 9.81};
  s.rate_of_turn = {0.01, 0.02, -0.5};
  s.magnetic = {0.3, -0.7, -0.8};
  s.counter = 4711;
  for (uint32_t settings : {0x1u, 0x5u}) {  // quaternion or Euler, with the sample counter
    const auto payload = encodeMtData(s, 0x0006, settings);
    EXPECT_EQ(payload.size(), 36u + (settings == 0x5u ? 12u : 16u) + 2u);
    Sample d;
    std::string err;
    ASSERT_TRUE(decodeMtData(payload, 0x0006, settings, &d, &err)) << err;
    std::array<double, 4> q;
    ASSERT_TRUE(orientation(d, &q));
    EXPECT_EQ(d.has_euler, settings == 0x5u);
    const auto e = eulerFromQuaternion(q);
    EXPECT_NEAR(e[2], 120.0, 1e-4);
    EXPECT_NEAR(e[0], 5.0, 1e-4);
    EXPECT_NEAR(d.acceleration[2], 9.81, 1e-5);
    EXPECT_NEAR(d.rate_of_turn[2], -0.5, 1e-6);
    EXPECT_EQ(d.counter, 4711);
  }
}
