// The four protocol sessions with the shared runner (serial_device.h), each against the device-side class its
// emulator uses, over a real pseudo-terminal: the handshake, the data the device sent arriving intact, corrupt bytes
// dropped and counted, an unplugged device reconnected, and each driver's own duties (the Hokuyo's error codes, the
// legacy Xsens layout, the reader's memory, the MCU's commands, watchdog policy and releases).
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <mutex>
#include <thread>
#include <unistd.h>

#include <gtest/gtest.h>

#include "rescue_drivers/iso15693_host.h"
#include "rescue_drivers/mcu_host.h"
#include "rescue_drivers/scip2_host.h"
#include "rescue_drivers/serial_device.h"
#include "rescue_drivers/xbus_host.h"

using namespace rescue_drivers;
using Clock = std::chrono::steady_clock;

namespace {

// A device on the master side of a pseudo-terminal, run on its own thread: `on_bytes` answers what the host sent,
// `tick` (every period) produces what the device streams by itself. Faults: corrupt the next outgoing bytes, go deaf
// (ignore what arrives), unplug for a while.
class DeviceThread {
 public:
  DeviceThread(const std::string& name, std::function<std::string(const std::string&)> on_bytes,
               std::function<std::string()> tick, int period_ms)
      : link_(::testing::TempDir() + name + "_" + std::to_string(::getpid())),
        pty_(link_),
        on_bytes_(std::move(on_bytes)),
        tick_(std::move(tick)),
        period_ms_(period_ms) {
    std::string err;
    EXPECT_TRUE(pty_.plug(&err)) << err;
    thread_ = std::thread([this] { run(); });
  }
  ~DeviceThread() {
    running_ = false;
    thread_.join();
  }
  const std::string& link() const { return link_; }
  void corruptNext() { corrupt_ = true; }
  void garbage(const std::string& bytes) {
    std::lock_guard<std::mutex> l(mutex_);
    garbage_ += bytes;
  }
  void deafFor(int ms) { deaf_until_ = Clock::now() + std::chrono::milliseconds(ms); }
  void unplugFor(int ms) {
    std::lock_guard<std::mutex> l(mutex_);
    pty_.unplug();
    replug_at_ = Clock::now() + std::chrono::milliseconds(ms);
  }

 private:
  void send(std::string bytes) {
    if (bytes.empty()) return;
    if (corrupt_.exchange(false)) bytes[bytes.size() / 2] ^= 0x20;
    std::string g;
    {
      std::lock_guard<std::mutex> l(mutex_);
      g.swap(garbage_);
    }
    pty_.write(g + bytes);
  }
  void run() {
    auto next = Clock::now();
    char buf[4096];
    while (running_) {
      {
        std::lock_guard<std::mutex> l(mutex_);
        if (!pty_.plugged()) {
          if (Clock::now() < replug_at_) {
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
            continue;
          }
          std::string err;
          pty_.plug(&err);
        }
      }
      const int n = pty_.read(buf, sizeof buf, 2);
      if (n > 0 && Clock::now() >= deaf_until_.load()) send(on_bytes_(std::string(buf, n)));
      if (tick_ && Clock::now() >= next) {
        next += std::chrono::milliseconds(period_ms_);
        send(tick_());
      }
    }
  }
  std::string link_;
  PseudoTerminal pty_;
  std::function<std::string(const std::string&)> on_bytes_;
  std::function<std::string()> tick_;
  int period_ms_;
  std::thread thread_;
  std::atomic<bool> running_{true}, corrupt_{false};
  std::atomic<Clock::time_point> deaf_until_{Clock::time_point()};
  std::mutex mutex_;
  std::string garbage_;
  Clock::time_point replug_at_;
};

double hostNow() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

SerialDeviceOptions serial(const std::string& port) {
  SerialDeviceOptions o;
  o.port = port;
  o.reconnect_min = 0.05;
  o.reconnect_max = 0.2;
  return o;
}

// Waits up to timeout_s for cond.
bool eventually(const std::function<bool()>& cond, double timeout_s = 3.0) {
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < until) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return cond();
}

auto quiet = [](SerialDeviceRunner::Level, const std::string&) {};

}  // namespace

TEST(Sessions, HokuyoStreamsScansKeepsErrorCodesAndReconnects) {
  scip2::Device device;
  std::mutex m;
  std::string line;
  uint32_t clock = 0;
  // 682 steps: a ramp of ranges with the two error codes at known steps.
  std::vector<uint32_t> fed(682);  // steps AMIN..AMAX of a URG-04LX
  for (size_t k = 0; k < fed.size(); ++k) fed[k] = 500 + static_cast<uint32_t>(k);
  fed[10] = 0;  // nothing within range
  fed[20] = 1;  // low intensity
  DeviceThread dev(
      "hokuyo",
      [&](const std::string& in) {
        std::lock_guard<std::mutex> l(m);
        std::string out;
        for (char c : in) {
          if (c != '\n') {
            line += c;
            continue;
          }
          out += device.handle(line);
          line.clear();
        }
        return out;
      },
      [&] {
        std::lock_guard<std::mutex> l(m);
        clock += 100;
        return device.streaming() ? device.scanReply(fed, clock) : std::string();
      },
      100);
  std::mutex scans_m;
  std::vector<scip2::Scan> scans;
  scip2::HostSession session(scip2::HostOptions(), [&](const scip2::Scan& s) {
    std::lock_guard<std::mutex> l(scans_m);
    scans.push_back(s);
  });
  SerialDeviceRunner runner(serial(dev.link()), session, hostNow, quiet);
  runner.start();
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(scans_m);
    return scans.size() >= 3;
  }));
  {
    std::lock_guard<std::mutex> l(scans_m);
    const scip2::Scan& s = scans.back();
    ASSERT_EQ(s.data.ranges.size(), fed.size());
    EXPECT_EQ(s.data.ranges, fed);
    EXPECT_GT(s.stamp, 0.0);
    EXPECT_EQ(s.params.dmin, 20);
    // REP 117: code 0 is no return (+inf), any other code below DMIN a failed reading (NaN).
    EXPECT_TRUE(std::isinf(scip2::rangeOf(s.data.ranges[10], s.params.dmin)));
    EXPECT_TRUE(std::isnan(scip2::rangeOf(s.data.ranges[20], s.params.dmin)));
    EXPECT_FLOAT_EQ(scip2::rangeOf(s.data.ranges[30], s.params.dmin), 0.530f);
  }
  // A corrupt scan is dropped and counted; none with wrong ranges is delivered.
  dev.corruptNext();
  dev.garbage("junk\n\n");
  ASSERT_TRUE(eventually([&] {
    const auto st = session.stats();
    return st.parser.bad_checksum + st.parser.malformed > 0;
  }));
  {
    std::lock_guard<std::mutex> l(scans_m);
    for (const auto& s : scans) EXPECT_EQ(s.data.ranges, fed);
  }
  // Unplugged: the scans stop, the runner reconnects (a new handshake) and they flow again.
  dev.unplugFor(300);
  ASSERT_TRUE(eventually([&] { return runner.status().connects >= 2; }, 5.0)) << runner.status().last_error;
  const size_t before = [&] {
    std::lock_guard<std::mutex> l(scans_m);
    return scans.size();
  }();
  EXPECT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(scans_m);
    return scans.size() > before + 2;
  }));
  EXPECT_GE(runner.status().disconnects, 1u);
  runner.stop();
}

TEST(Sessions, XsensConfiguresTheDeviceAndDeliversItsSamples) {
  for (const std::string format : {"mtdata2", "mtdata_euler"}) {
    xbus::Device device;
    xbus::StreamParser parser;
    std::mutex m;
    const double yaw = 0.7;
    DeviceThread dev(
        "xsens_" + format,
        [&](const std::string& in) {
          std::lock_guard<std::mutex> l(m);
          parser.feed(reinterpret_cast<const uint8_t*>(in.data()), in.size());
          std::string out;
          xbus::Message msg;
          while (parser.next(&msg))
            for (const auto& r : device.handle(msg)) {
              const auto b = xbus::encode(r);
              out.append(b.begin(), b.end());
            }
          return out;
        },
        [&] {
          std::lock_guard<std::mutex> l(m);
          xbus::Sample s;
          s.has_quaternion = s.has_acceleration = s.has_rate_of_turn = true;
          s.quaternion = {std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2)};
          s.acceleration = {0.1, -0.2, 9.81};
          s.rate_of_turn = {0.0, 0.0, 0.25};
          auto msg = device.measurement(s);
          if (!msg) return std::string();
          const auto b = xbus::encode(*msg);
          return std::string(b.begin(), b.end());
        },
        10);
    std::mutex sm;
    std::vector<xbus::Sample> samples;
    xbus::HostOptions o;
    o.message_format = format;
    xbus::HostSession session(o, [&](const xbus::Sample& s, double) {
      std::lock_guard<std::mutex> l(sm);
      samples.push_back(s);
    });
    SerialDeviceRunner runner(serial(dev.link()), session, hostNow, quiet);
    runner.start();
    ASSERT_TRUE(eventually([&] {
      std::lock_guard<std::mutex> l(sm);
      return samples.size() >= 10;
    })) << format;
    EXPECT_EQ(device.legacy(), format != "mtdata2");
    {
      std::lock_guard<std::mutex> l(sm);
      const xbus::Sample& s = samples.back();
      const double got = 2.0 * std::atan2(s.quaternion[3], s.quaternion[0]);
      EXPECT_NEAR(got, yaw, format == "mtdata2" ? 1e-6 : 1e-4) << format;  // legacy: Euler angles in floats
      EXPECT_NEAR(s.acceleration[2], 9.81, 1e-5);
      EXPECT_NEAR(s.rate_of_turn[2], 0.25, 1e-6);
    }
    dev.corruptNext();
    EXPECT_TRUE(eventually([&] { return session.stats().parser.bad_checksum > 0; })) << format;
    // The corrupt frame is a gap in the packet counter (two if the resynchronisation took the next one with it).
    EXPECT_TRUE(eventually([&] { return session.stats().lost_samples >= 1u; })) << format;
    EXPECT_LE(session.stats().lost_samples, 2u) << format;
    runner.stop();
  }
}

TEST(Sessions, RfidReaderInventoriesAndServesTagMemory) {
  iso15693::ReaderDevice device;
  iso15693::Uid uid;
  ASSERT_TRUE(iso15693::uidFromHex("E0070000000000A1", &uid));
  device.field[uid] = std::vector<uint8_t>(256, 0);
  iso15693::StreamParser parser;
  std::mutex m;
  DeviceThread dev(
      "rfid",
      [&](const std::string& in) {
        std::lock_guard<std::mutex> l(m);
        parser.feed(reinterpret_cast<const uint8_t*>(in.data()), in.size());
        std::string out;
        iso15693::Frame f;
        while (parser.next(&f)) {
          const auto r = device.handle(f);
          out.append(r.begin(), r.end());
        }
        return out;
      },
      nullptr, 0);
  std::mutex im;
  std::vector<std::string> seen;
  iso15693::ReaderOptions o;
  o.inventory_rate = 20.0;
  iso15693::ReaderSession session(
      o,
      [&](const std::vector<iso15693::Uid>& uids, double) {
        std::lock_guard<std::mutex> l(im);
        for (const auto& u : uids) seen.push_back(iso15693::uidToHex(u));
      },
      hostNow);
  SerialDeviceRunner runner(serial(dev.link()), session, hostNow, quiet);
  runner.start();
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(im);
    return seen.size() >= 3;
  }));
  EXPECT_EQ(seen.front(), "E0070000000000A1");
  // 200 bytes: more than one command of 32 blocks each way.
  std::vector<uint8_t> data(200);
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>(i * 7 + 3);
  std::string msg;
  ASSERT_TRUE(session.writeMemory("E0070000000000A1", 16, data, &msg)) << msg;
  std::vector<uint8_t> back;
  ASSERT_TRUE(session.readMemory("E0070000000000A1", 16, 200, &back, &msg)) << msg;
  EXPECT_EQ(back, data);
  EXPECT_FALSE(session.readMemory("E0070000000000FF", 0, 4, &back, &msg)) << "a tag not in the field";
  EXPECT_FALSE(session.readMemory("not hex", 0, 4, &back, &msg));
  EXPECT_NE(msg.find("bad request"), std::string::npos);
  // A corrupt reply is retried, and the read still returns the right bytes.
  dev.corruptNext();
  ASSERT_TRUE(session.readMemory("E0070000000000A1", 16, 200, &back, &msg)) << msg;
  EXPECT_EQ(back, data);
  EXPECT_GE(session.stats().retried, 1u);
  // Unplugged: requests fail at once with the reason, then the reader is back.
  dev.unplugFor(400);
  ASSERT_TRUE(eventually([&] { return !runner.status().connected; }));
  EXPECT_FALSE(session.readMemory("E0070000000000A1", 0, 4, &back, &msg));
  EXPECT_NE(msg.find("not connected"), std::string::npos) << msg;
  ASSERT_TRUE(eventually([&] { return runner.status().connected; }, 5.0));
  EXPECT_TRUE(session.readMemory("E0070000000000A1", 16, 8, &back, &msg)) << msg;
  runner.stop();
}

TEST(Sessions, McuDrivesWithItsWatchdogPolicyAndReleases) {
  mcu::Ident ident;
  ident.robot = mcu::ZERG;
  mcu::Device device(ident);
  mcu::StreamParser parser;
  std::mutex m;
  uint16_t seq = 0;
  uint8_t tags = 3;
  auto t0 = Clock::now();
  auto now = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  auto frames = [](const std::vector<mcu::Frame>& fs) {
    std::string out;
    for (const auto& f : fs) {
      const auto b = mcu::encode(f);
      out.append(b.begin(), b.end());
    }
    return out;
  };
  DeviceThread dev(
      "mcu",
      [&](const std::string& in) {
        std::lock_guard<std::mutex> l(m);
        parser.feed(reinterpret_cast<const uint8_t*>(in.data()), in.size());
        std::vector<mcu::Frame> out;
        mcu::Frame f;
        while (parser.next(&f)) {
          for (const auto& r : device.handle(f, now())) out.push_back(r);
          while (!device.release_requests.empty()) {
            const uint8_t id = device.release_requests.front();
            device.release_requests.erase(device.release_requests.begin());
            out.push_back(mcu::Frame{mcu::RELEASE_DONE,
                                     {id, tags ? uint8_t(mcu::RELEASED) : uint8_t(mcu::MAGAZINE_EMPTY),
                                      static_cast<uint8_t>(tags ? --tags : 0)}});
          }
        }
        return frames(out);
      },
      [&] {
        std::lock_guard<std::mutex> l(m);
        device.update(now());
        mcu::SensorFrame s;
        s.sequence = seq++;
        s.mcu_time_us = static_cast<uint32_t>(now() * 1e6);
        s.battery_mv = 24000;
        s.flags = (device.motorsEnabled() ? mcu::MOTORS_ENABLED : 0) | (device.tripped() ? mcu::WATCHDOG_TRIPPED : 0);
        return frames({mcu::encodeSensors(s)});
      },
      20);
  std::atomic<int> frames_seen{0};
  std::vector<mcu::Event> events;
  std::mutex em;
  mcu::HostOptions o;
  mcu::HostSession session(
      o, [&](const mcu::SensorFrame&, double, const std::array<double, 4>&) { ++frames_seen; },
      [&](mcu::Event e) {
        std::lock_guard<std::mutex> l(em);
        events.push_back(e);
      });
  SerialDeviceRunner runner(serial(dev.link()), session, hostNow, quiet);
  runner.start();
  ASSERT_TRUE(eventually([&] { return frames_seen > 5 && session.stats().motors_enabled; }));
  EXPECT_EQ(session.stats().ident.watchdog_ms, 300);
  // Before the stack's first command a trip is the start-up: re-armed without a report.
  dev.deafFor(500);
  ASSERT_TRUE(eventually([&] { return session.stats().tripped; }));
  ASSERT_TRUE(eventually([&] { return !session.stats().tripped && session.stats().motors_enabled; }));
  EXPECT_EQ(session.stats().trips, 0u);
  EXPECT_GE(session.stats().rearms, 1u);
  // A twist reaches the wheels as side speeds.
  ASSERT_TRUE(session.setTwist(0.3, 0.5));
  double left, right;
  mcu::sideSpeeds(0.3, 0.5, o.track_width, &left, &right);
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return std::abs(device.leftSpeed() - left) < 2e-3 && std::abs(device.rightSpeed() - right) < 2e-3;
  }));
  EXPECT_FALSE(session.setTwist(std::nan(""), 0.0));
  // Now a trip stops a robot that was driven: reported once, and the motors re-armed from rest.
  dev.deafFor(500);
  ASSERT_TRUE(eventually([&] { return session.stats().trips == 1u; }));
  {
    std::lock_guard<std::mutex> l(em);
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(events[0], mcu::Event::WATCHDOG_TRIPPED);
  }
  ASSERT_TRUE(eventually([&] { return !session.stats().tripped; }));
  // The twist is older than cmd_vel_timeout by now: the robot stands.
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return device.leftSpeed() == 0.0;
  }));
  // Releases: three tags, then the magazine is empty.
  for (int k = 2; k >= 0; --k) {
    const auto r = session.release();
    EXPECT_TRUE(r.success) << r.message;
    EXPECT_EQ(r.remaining, k);
  }
  const auto empty = session.release();
  EXPECT_FALSE(empty.success);
  EXPECT_EQ(empty.message, "the releaser is empty");
  runner.stop();
}
