// MCU protocol (doc/mcu_protocol.md): the CRC's check value, frames checked byte by byte against hand-computed
// vectors, the sensor frame both ways, a stream with junk, corruption and truncation, the device's watchdog and its
// re-arming, the skid-steer conversion, and the 32-bit microsecond clock's wrap.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "rescue_drivers/clock_sync.h"
#include "rescue_drivers/mcu.h"

using namespace rescue_drivers;
using namespace rescue_drivers::mcu;

namespace {
std::vector<Frame> parseAll(const std::vector<uint8_t>& bytes, StreamParser* p) {
  p->feed(bytes.data(), bytes.size());
  std::vector<Frame> out;
  Frame f;
  while (p->next(&f)) out.push_back(f);
  return out;
}
SensorFrame sample(uint16_t seq) {
  SensorFrame s;
  s.sequence = seq;
  s.mcu_time_us = 4000000000u + seq;
  s.ticks = {-5, 123456789, -2000000000, 7};
  s.battery_mv = 24120;
  s.front_flipper_mrad = -1571;
  s.rear_flipper_mrad = kAbsent;
  s.touch = {0x0001, 0x0200, 0x03FF, 0};
  s.servo_mrad = -350;
  s.tags_remaining = 42;
  s.flags = MOTORS_ENABLED;
  return s;
}
}  // namespace

TEST(Mcu, CrcCheckValue) {
  const std::string check = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const uint8_t*>(check.data()), check.size()), 0x29B1);  // CRC-16/CCITT-FALSE
}

TEST(Mcu, FramesByteByByte) {
  // HELLO: LEN 1, type 0x01, CRC over 01 01 = 0x3E1F (computed bit by bit).
  EXPECT_EQ(encode(hello()), (std::vector<uint8_t>{0xA5, 0x5A, 0x01, 0x01, 0x3E, 0x1F}));
  // +0.5 m/s left, -0.5 m/s right: 500 = 01F4, -500 = FE0C; CRC over 05 10 01 F4 FE 0C = 0xF12F.
  EXPECT_EQ(encode(driveWheels(0.5, -0.5)),
            (std::vector<uint8_t>{0xA5, 0x5A, 0x05, 0x10, 0x01, 0xF4, 0xFE, 0x0C, 0xF1, 0x2F}));
  EXPECT_EQ(driveRelays(5, -3, 0, 1).payload, (std::vector<uint8_t>{0x01, 0xFF, 0x00, 0x01}));
  EXPECT_EQ(setServo(0.35).payload, (std::vector<uint8_t>{0x01, 0x5E}));  // 350 mrad
  EXPECT_EQ(driveWheels(std::nan(""), 100.0).payload,
            (std::vector<uint8_t>{0x00, 0x00, 0x7F, 0xFF}));  // NaN -> 0, clamp
}

TEST(Mcu, SensorFrameRoundTrip) {
  const SensorFrame s = sample(7);
  const Frame f = encodeSensors(s);
  ASSERT_EQ(f.payload.size(), 40u);
  EXPECT_EQ(f.payload[0], 0x00);
  EXPECT_EQ(f.payload[1], 0x07);
  SensorFrame d;
  std::string err;
  ASSERT_TRUE(decodeSensors(f, &d, &err)) << err;
  EXPECT_EQ(d.sequence, 7);
  EXPECT_EQ(d.mcu_time_us, s.mcu_time_us);
  EXPECT_EQ(d.ticks, s.ticks);
  EXPECT_EQ(d.battery_mv, 24120);
  EXPECT_EQ(d.front_flipper_mrad, -1571);
  EXPECT_EQ(d.rear_flipper_mrad, kAbsent);
  EXPECT_EQ(d.touch, s.touch);
  EXPECT_EQ(d.servo_mrad, -350);
  EXPECT_EQ(d.tags_remaining, 42);
  EXPECT_EQ(d.flags, MOTORS_ENABLED);

  Frame shorter = f;
  shorter.payload.pop_back();
  EXPECT_FALSE(decodeSensors(shorter, &d, &err));
  Frame flags = f;
  flags.payload.back() = 0x80;
  EXPECT_FALSE(decodeSensors(flags, &d, &err));
  Ident i;
  i.robot = LURKER, i.rate_hz = 25, i.watchdog_ms = 250, i.ticks_per_meter = 123456;
  Ident j;
  ASSERT_TRUE(decodeIdent(encodeIdent(i), &j, &err)) << err;
  EXPECT_EQ(j.robot, LURKER);
  EXPECT_EQ(j.rate_hz, 25);
  EXPECT_EQ(j.watchdog_ms, 250);
  EXPECT_EQ(j.ticks_per_meter, 123456u);
}

TEST(Mcu, StreamSurvivesJunkCorruptionAndTruncation) {
  std::mt19937 rng(3);
  std::vector<uint8_t> stream;
  int good = 0;
  for (int k = 0; k < 300; ++k) {
    std::vector<uint8_t> b = encode(encodeSensors(sample(static_cast<uint16_t>(k))));
    const int fault = k % 5;
    if (fault == 1) b[4 + rng() % (b.size() - 4)] ^= static_cast<uint8_t>(1u << (rng() % 8));
    if (fault == 2) b.resize(b.size() / 2);
    if (fault == 3) stream.insert(stream.end(), {0xA5, 0x5A, 0xFF, 0xA5, 0x13, 0x00});  // a sync with a bad LEN
    if (fault != 1 && fault != 2) ++good;
    stream.insert(stream.end(), b.begin(), b.end());
  }
  StreamParser p;
  int ok = 0;
  for (const Frame& f : parseAll(stream, &p)) {
    SensorFrame s;
    std::string err;
    ASSERT_TRUE(decodeSensors(f, &s, &err)) << err;
    const int k = s.sequence;
    EXPECT_NE(k % 5, 1) << "a corrupt frame came through";
    EXPECT_NE(k % 5, 2) << "a truncated frame came through";
    EXPECT_EQ(s.ticks, sample(0).ticks);
    ++ok;
  }
  // A truncated frame swallows the start of the next (its CRC fails there), which is then lost too: at least the
  // frames not adjacent to a truncation arrive.
  EXPECT_GE(ok, good - 60);
  EXPECT_LE(ok, good);
  EXPECT_GE(p.stats().bad_crc, 60u);
  EXPECT_GE(p.stats().bad_length, 60u);
}

TEST(Mcu, ParserBufferIsBoundedOnEndlessJunk) {
  StreamParser p;
  std::vector<uint8_t> junk(100000, 0xA5);
  Frame f;
  p.feed(junk.data(), junk.size());
  EXPECT_FALSE(p.next(&f));
  const std::vector<uint8_t> b = encode(hello());
  p.feed(b.data(), b.size());
  ASSERT_TRUE(p.next(&f));
  EXPECT_EQ(f.type, HELLO);
}

TEST(Mcu, DeviceHoldsMotorsUntilArmedAndTripsItsWatchdog) {
  Ident id;
  id.watchdog_ms = 300;
  Device d(id);
  double t = 0;
  d.handle(driveWheels(0.4, 0.4), t);
  EXPECT_FALSE(d.motorsEnabled());
  EXPECT_EQ(d.leftSpeed(), 0.0) << "motors run before the host armed them";
  d.handle(enable(true), t);
  d.handle(driveWheels(0.4, 0.2), t);
  EXPECT_TRUE(d.motorsEnabled());
  EXPECT_DOUBLE_EQ(d.leftSpeed(), 0.4);
  EXPECT_DOUBLE_EQ(d.rightSpeed(), 0.2);
  // Commands every 0.1 s keep it running.
  for (int k = 1; k <= 10; ++k) {
    t = 0.1 * k;
    EXPECT_FALSE(d.update(t));
    d.handle(driveWheels(0.4, 0.2), t);
  }
  // Silence: at 0.29 s still running, past 0.30 s stopped, once.
  EXPECT_FALSE(d.update(t + 0.29));
  EXPECT_TRUE(d.update(t + 0.31));
  EXPECT_FALSE(d.update(t + 0.5));
  EXPECT_TRUE(d.tripped());
  EXPECT_EQ(d.leftSpeed(), 0.0);
  EXPECT_EQ(d.trips, 1u);
  // Commands alone do not restart the motors; re-arming does, from rest.
  d.handle(driveWheels(0.4, 0.2), t + 0.6);
  EXPECT_EQ(d.leftSpeed(), 0.0);
  d.handle(enable(true), t + 0.7);
  EXPECT_FALSE(d.tripped());
  EXPECT_EQ(d.leftSpeed(), 0.0) << "the command from before the trip resumed";
  d.handle(driveWheels(0.1, 0.1), t + 0.75);
  EXPECT_DOUBLE_EQ(d.leftSpeed(), 0.1);
}

TEST(Mcu, DeviceAnswersAndRefuses) {
  Device d(Ident{});
  auto r = d.handle(hello(), 0);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].type, IDENT);
  r = d.handle(Frame{0x55, {}}, 0);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].type, ERROR);
  EXPECT_EQ(r[0].payload, (std::vector<uint8_t>{UNKNOWN_TYPE, 0x55}));
  r = d.handle(Frame{DRIVE_WHEELS, {1, 2}}, 0);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].payload, (std::vector<uint8_t>{BAD_LENGTH, DRIVE_WHEELS}));
  d.handle(releaseTag(9), 0);
  EXPECT_EQ(d.release_requests, (std::vector<uint8_t>{9}));
  d.handle(enable(true), 0);
  d.handle(driveRelays(1, -1, 1, 0), 0);
  EXPECT_EQ(d.relays(), (std::array<int8_t, 4>{1, -1, 1, 0}));
  d.handle(setServo(-0.2), 0);
  EXPECT_NEAR(d.servoRad(), -0.2, 1e-9);
}

TEST(Mcu, SkidSteerConversionIsInvertible) {
  double l, r, v, w;
  sideSpeeds(0.5, 1.0, 0.4, &l, &r);
  EXPECT_DOUBLE_EQ(l, 0.3);
  EXPECT_DOUBLE_EQ(r, 0.7);
  bodyTwist(l, r, 0.4, &v, &w);
  EXPECT_DOUBLE_EQ(v, 0.5);
  EXPECT_DOUBLE_EQ(w, 1.0);
}

TEST(ClockSync, MicrosecondCounterWrapsAt32Bits) {
  ClockSync c(20, 32, 1e-6);
  const double a = c.stamp(0xFFFFFF00u, 100.0);       // 256 us before the wrap
  const double b = c.stamp(0x00000100u, 100.000512);  // 256 us after it
  EXPECT_NEAR(b - a, 512e-6, 1e-9);
  EXPECT_NEAR(c.unrolled(0x00000200u) - c.unrolled(0x00000300u), -256e-6, 1e-9);
}

TEST(ClockSync, SameClockTakesTheCounterAtItsNearestWrap) {
  // A 24-bit millisecond counter running on simulated time 1767225613.29 s; the host's view of that clock lags by
  // 0.3 s (more than any transmission delay): the stamp is still the counter's own time.
  const double t = 1767225613.290;
  const uint32_t count = static_cast<uint32_t>(static_cast<uint64_t>(std::llround(t * 1000.0)) & 0xFFFFFF);
  ClockSync c(10, 24, 1e-3);
  c.setSameClock(true);
  EXPECT_NEAR(c.stamp(count, t - 0.3), t, 1e-6);
  EXPECT_NEAR(c.stamp(count, t + 0.3), t, 1e-6);
  // The least-delay estimate would be biased by the lag.
  ClockSync d(10, 24, 1e-3);
  d.stamp(count, t - 0.3);
  EXPECT_NEAR(d.stamp(count, t - 0.3), t - 0.3, 1e-6);
}
