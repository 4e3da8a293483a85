// The simulator's motion, sensor, slip, gait, RFID, radio and camera models against their configured parameters.
#include <cmath>
#include <algorithm>
#include <functional>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "rescue_sim/simulator.h"
#include "test_world.h"

using rescue_sim_test::room;

using namespace rescue_sim;

namespace {

AgentSpec agent(const char* name, AgentSpec::Type type, double x, double y, double theta) {
  AgentSpec a = defaultsFor(type);
  a.name = name;
  a.x = x;
  a.y = y;
  a.theta = theta;
  return a;
}

Scenario base(double duration = 10.0) {
  Scenario s;
  s.name = "test";
  s.duration = duration;
  s.camera.enabled = false;
  return s;
}

struct Recorder : SimSink {
  std::vector<LaserScanOut> scans;
  std::vector<ImuOut> imus;
  std::vector<WheelOut> wheels_out;
  std::vector<RfidOut> rfids;
  std::vector<TagDropOut> drops;
  std::vector<TruthOut> truths;
  std::vector<std::vector<RadioLinkOut>> radios;
  int clocks = 0;
  void clock(double) override { ++clocks; }
  void laser(const LaserScanOut& o) override { scans.push_back(o); }
  void imu(const ImuOut& o) override { imus.push_back(o); }
  void wheels(const WheelOut& o) override { wheels_out.push_back(o); }
  void rfid(const RfidOut& o) override { rfids.push_back(o); }
  void tagDropped(const TagDropOut& o) override { drops.push_back(o); }
  void truth(const TruthOut& o) override { truths.push_back(o); }
  void radio(double, const std::vector<RadioLinkOut>& l) override { radios.push_back(l); }
};

void run(Simulator& sim, SimSink& sink) {
  while (!sim.finished()) sim.step(sink);
}

}  // namespace

TEST(Motion, FollowsItsRouteAndStopsAtTheEnd) {
  Scenario s = base(40.0);
  AgentSpec a = agent("zerg1", AgentSpec::ZERG, 1.0, 1.0, 0.0);
  a.route = {{6.0, 1.0}, {6.0, 4.0}};
  s.agents.push_back(a);
  Simulator sim(s, room(8.0, 5.0));
  Recorder r;
  run(sim, r);
  const AgentTruth& t = sim.agentTruth(0);
  EXPECT_NEAR(t.pose.x, 6.0, 0.15);
  EXPECT_NEAR(t.pose.y, 4.0, 0.15);
  EXPECT_NEAR(t.distance, 8.0, 0.5);
  EXPECT_EQ(t.v, 0.0);
  // Sensor rates over 40 s: clock 100 Hz, IMU 100 Hz, encoders 20 Hz, laser 10 Hz, truth 50 Hz (+1 initial).
  EXPECT_EQ(r.clocks, 4000);
  EXPECT_EQ(r.imus.size(), 4000u);
  EXPECT_EQ(r.wheels_out.size(), 800u);
  EXPECT_EQ(r.scans.size(), 400u);
  EXPECT_EQ(r.truths.size(), 2001u);
}

TEST(Laser, RangesMatchTheRoomGeometry) {
  Scenario s = base(0.1);
  AgentSpec a = agent("zerg1", AgentSpec::ZERG, 2.0, 2.5, 0.0);
  a.lasers[0].range_max = 30.0;
  a.lasers[0].dropout_probability = 0.0;
  s.agents.push_back(a);
  Simulator sim(s, room(8.0, 5.0));
  Recorder r;
  run(sim, r);
  ASSERT_FALSE(r.scans.empty());
  const LaserScanOut& scan = r.scans.front();
  ASSERT_EQ(scan.ranges.size(), 683u);
  const double lx = 2.0 + 0.1;  // laser mounted 0.1 m ahead
  double err = 0.0;
  for (size_t k = 0; k < scan.ranges.size(); ++k) {
    const double b = -0.5 * scan.spec->fov + k * scan.spec->fov / (scan.spec->beams - 1);
    err += std::abs(scan.ranges[k] - sim.map().raycast(lx, 2.5, b, 30.0));
  }
  EXPECT_LT(err / scan.ranges.size(), 0.012);      // mean |N(0, 0.01)| = 0.008
  EXPECT_NEAR(scan.ranges[341], 7.95 - lx, 0.05);  // straight ahead: the wall at x = 7.95
}

TEST(Laser, OutOfRangeIsInfiniteAndDropoutsAreNaN) {
  Scenario s = base(1.0);
  AgentSpec a = agent("zerg1", AgentSpec::ZERG, 2.0, 2.5, 0.0);
  a.lasers[0].dropout_probability = 0.1;
  s.agents.push_back(a);
  Simulator sim(s, room(20.0, 5.0));
  Recorder r;
  run(sim, r);
  size_t inf = 0, nan = 0, total = 0, inf_ahead = 0, ahead = 0;
  for (const auto& sc : r.scans)
    for (size_t k = 0; k < sc.ranges.size(); ++k) {
      const float v = sc.ranges[k];
      inf += std::isinf(v);
      nan += std::isnan(v);
      ++total;
      // Straight ahead (+-2 degrees) the wall is 17.85 m away, beyond the 4 m range: no return, or a failed beam.
      if (std::abs(static_cast<double>(k) - 341.0) <= 5.0) ++ahead, inf_ahead += std::isinf(v) || std::isnan(v);
    }
  EXPECT_EQ(inf_ahead, ahead);
  // REP 117: the 10 % failed beams are NaN (REP 117's erroneous reading), never +inf (which would clear space).
  EXPECT_NEAR(static_cast<double>(nan) / total, 0.1, 0.02);
  EXPECT_GT(static_cast<double>(inf) / total, 0.05);
  EXPECT_LT(static_cast<double>(inf) / total, 0.5);
}

TEST(Laser, TiltedBeamHitsFlatGroundAtItsGeometricRange) {
  Scenario s = base(0.1);
  s.agents.push_back(agent("lurker1", AgentSpec::LURKER, 2.0, 2.5, 0.0));
  Simulator sim(s, room(8.0, 5.0));
  Pose3D sensor;
  sensor.x = 2.0;
  sensor.y = 2.5;
  sensor.z = 0.45;
  const double pitch = 35.0 * M_PI / 180.0;
  EXPECT_NEAR(sim.castBeam3D(sensor, 0.0, pitch, 0.0, 4.0), 0.45 / std::sin(pitch), 1e-3);
  // A beam 60 deg to the side travels further before reaching the ground: z / (cos(60) sin(35)).
  EXPECT_NEAR(sim.castBeam3D(sensor, M_PI / 3, pitch, 0.0, 4.0), 0.45 / (0.5 * std::sin(pitch)), 1e-3);
}

TEST(Laser, TiltedBeamSeesARamp) {
  Scenario s = base(0.1);
  HeightPrimitive ramp;
  ramp.x0 = 2.5;
  ramp.x1 = 4.5;
  ramp.y0 = 1.0;
  ramp.y1 = 4.0;
  ramp.rise = 0.4;  // slope 0.2
  s.heights.push_back(ramp);
  s.agents.push_back(agent("lurker1", AgentSpec::LURKER, 2.0, 2.5, 0.0));
  Simulator sim(s, room(8.0, 5.0));
  Pose3D sensor;
  sensor.x = 2.0;
  sensor.y = 2.5;
  sensor.z = 0.45;
  const double pitch = 35.0 * M_PI / 180.0, t = std::tan(pitch);
  // Ground hit x solves 0.45 - (x - 2) t = 0.2 (x - 2.5): x = (0.45 + 2 t + 0.5) / (t + 0.2).
  const double x = (0.45 + 2.0 * t + 0.5) / (t + 0.2);
  EXPECT_NEAR(sim.castBeam3D(sensor, 0.0, pitch, 0.0, 4.0), (x - 2.0) / std::cos(pitch), 2e-3);
}

TEST(Slip, WheelsSlipWhereTheFloorIsLoose) {
  // A Zerg cruises at 0.4 m/s over dry concrete, then 30 m of loose debris, then concrete again.
  Scenario s = base(240.0);
  SlipperyZone z;
  z.area = {30.0, 60.0, 0.0, 10.0};
  ASSERT_TRUE(surfacePreset("loose_debris", &z.surface));
  s.slippery.push_back(z);
  s.noise.wheel_sigma_d = 0.0;
  AgentSpec a = agent("zerg1", AgentSpec::ZERG, 1.0, 5.0, 0.0);
  a.route = {{95.0, 5.0}};
  a.speed = 0.4;
  s.agents.push_back(a);
  Simulator sim(s, room(100.0, 10.0));
  struct Sink : Recorder {
    const Simulator* sim = nullptr;
    std::vector<double> x;  // truth x at each encoder sample
    void wheels(const WheelOut& o) override {
      Recorder::wheels(o);
      x.push_back(sim->agentTruth(0).pose.x);
    }
  } r;
  r.sim = &sim;
  run(sim, r);
  const double reach = 0.5 * s.wheels.axle_distance + 0.05;  // a wheel is in the zone up to L/2 beyond the body
  int inside = 0, inside_slipping = 0, outside_cruising = 0;
  double inside_slip = 0.0, outside_slip = 0.0;
  for (size_t k = 0; k < r.wheels_out.size(); ++k) {
    const WheelOut& w = r.wheels_out[k];
    const bool cruising = std::abs(w.velocity[0] + w.velocity[1] - 0.8) < 0.2 && r.x[k] > 3.0 && r.x[k] < 93.0;
    if (!cruising) continue;
    const double mean = 0.25 * (w.slip_ratio[0] + w.slip_ratio[1] + w.slip_ratio[2] + w.slip_ratio[3]);
    if (r.x[k] > 30.0 + reach && r.x[k] < 60.0 - reach) {
      ++inside;
      inside_slipping += w.slipping;
      inside_slip += mean;
    } else if (r.x[k] < 30.0 - reach || r.x[k] > 60.0 + reach) {
      ++outside_cruising;
      outside_slip += mean;
      EXPECT_FALSE(w.slipping) << "slipping on dry concrete at x = " << r.x[k];
    }
  }
  ASSERT_GT(inside, 1000);
  ASSERT_GT(outside_cruising, 1000);
  // Cruising, a wheel pushes its rolling resistance c_rr against mu: slip s0 ln(1 / (1 - c_rr / mu)); on concrete
  // (0.02 against 0.8, s0 0.05) 0.13 %, patches of 5 % hardly change it.
  const Surface& d = s.ground;
  EXPECT_NEAR(outside_slip / outside_cruising,
              d.slip_constant * std::log(1.0 / (1.0 - d.rolling_resistance / d.friction)), 0.0005);
  // On debris (0.12 against 0.5, s0 0.2) 5.5 % without patches, more with them (the curve is convex), but not
  // three times as much.
  const Surface& l = z.surface;
  const double smooth = l.slip_constant * std::log(1.0 / (1.0 - l.rolling_resistance / l.friction));
  EXPECT_GT(inside_slip / inside, smooth);
  EXPECT_LT(inside_slip / inside, 3.0 * smooth);
  EXPECT_GT(inside_slipping, inside / 50);
}

TEST(Slip, EncoderNoiseWithoutSlipMatchesSigmaD) {
  Scenario s = base(250.0);
  AgentSpec a = agent("zerg1", AgentSpec::ZERG, 1.0, 5.0, 0.0);
  a.route = {{99.0, 5.0}};
  a.speed = 0.4;
  s.agents.push_back(a);
  s.noise.wheel_sigma_d = 0.00816;
  Simulator sim(s, room(100.5, 10.0));
  Recorder r;
  run(sim, r);
  // Error of each wheel's travel over 1 m segments (2.5 s at 0.4 m/s = 50 encoder periods).
  std::vector<double> errors;
  for (size_t k = 50; k + 50 < r.wheels_out.size(); k += 50) {
    const WheelOut &a0 = r.wheels_out[k], &a1 = r.wheels_out[k + 50];
    if (std::abs(a1.velocity[0]) < 0.3 || std::abs(a0.velocity[0]) < 0.3) continue;  // cruising only
    for (int w = 0; w < 4; ++w) errors.push_back((a1.ticks[w] - a0.ticks[w]) / a1.ticks_per_meter - 1.0);
  }
  ASSERT_GT(errors.size(), 200u);
  double var = 0.0;
  for (double e : errors) var += e * e;
  var /= errors.size();
  EXPECT_NEAR(std::sqrt(var), 0.00816, 0.0015);
}

TEST(Gait, OneVerticalImpactPerStep) {
  Scenario s = base(30.0);
  AgentSpec a = agent("responder1", AgentSpec::PEDESTRIAN, 1.0, 5.0, 0.0);
  a.route = {{90.0, 5.0}};
  s.agents.push_back(a);
  s.noise.imu_accel_sigma = 0.0;
  Simulator sim(s, room(100.0, 10.0));
  Recorder r;
  run(sim, r);
  // Count maxima of the vertical specific force above g + impact / 2.
  int peaks = 0;
  for (size_t k = 1; k + 1 < r.imus.size(); ++k) {
    const double v = r.imus[k].accel[2];
    if (v > 9.80665 + 0.5 * a.step_impact && v >= r.imus[k - 1].accel[2] && v > r.imus[k + 1].accel[2]) ++peaks;
  }
  const double steps = sim.agentTruth(0).distance / a.step_length;
  EXPECT_NEAR(peaks, steps, 1.5);
  EXPECT_NEAR(steps / 30.0, a.step_frequency, 0.1);  // it walked at its step frequency (minus the first turn)
}

TEST(Imu, MagneticZoneBiasesTheHeading) {
  Scenario s = base(5.0);
  MagneticZone z;
  z.area = {0.0, 5.0, 0.0, 10.0};
  z.heading_bias = 0.35;
  s.magnetic.push_back(z);
  s.agents.push_back(agent("responder1", AgentSpec::PEDESTRIAN, 2.0, 5.0, 0.5));
  s.agents.push_back(agent("responder2", AgentSpec::PEDESTRIAN, 8.0, 5.0, 0.5));
  Simulator sim(s, room(10.0, 10.0));
  Recorder r;
  run(sim, r);
  double in = 0, out = 0;
  int nin = 0, nout = 0;
  for (const ImuOut& o : r.imus) {
    if (o.agent == "responder1") {
      in += o.yaw - 0.5;
      ++nin;
    } else {
      out += o.yaw - 0.5;
      ++nout;
    }
  }
  EXPECT_NEAR(in / nin, 0.35, 0.01);
  EXPECT_NEAR(out / nout, 0.0, 0.01);
}

TEST(Rfid, FootprintsOfRobotAndHuman) {
  Scenario s = base(1.0);
  s.tags = {{"E0070000000000A1", 2.09, 2.0},
            {"E0070000000000A2", 2.0, 2.08},
            {"E0070000000000A3", 6.25, 2.0},
            {"E0070000000000A4", 6.35, 2.0}};
  s.agents.push_back(agent("zerg1", AgentSpec::ZERG, 2.0, 2.0, 0.0));
  s.agents.push_back(agent("responder1", AgentSpec::PEDESTRIAN, 6.0, 2.0, 0.0));
  Simulator sim(s, room(10.0, 5.0));
  EXPECT_TRUE(sim.tagInReach(0, sim.tags()[0]));   // 9 cm ahead: inside 20 cm length
  EXPECT_FALSE(sim.tagInReach(0, sim.tags()[1]));  // 8 cm to the side: outside 15 cm width
  EXPECT_TRUE(sim.tagInReach(1, sim.tags()[2]));   // 25 cm < 30 cm
  EXPECT_FALSE(sim.tagInReach(1, sim.tags()[3]));  // 35 cm
  Recorder r;
  run(sim, r);
  ASSERT_EQ(r.rfids.size(), 10u);  // 5 Hz for 1 s, one tag each
  EXPECT_FALSE(r.rfids.front().self_deployed);
}

TEST(Rfid, TagMemoryReadWriteWithinReach) {
  Scenario s = base(1.0);
  s.tags = {{"E0070000000000A1", 2.0, 2.0}, {"E0070000000000A2", 5.0, 2.0}};
  s.agents.push_back(agent("zerg1", AgentSpec::ZERG, 2.0, 2.0, 0.0));
  Simulator sim(s, room(10.0, 5.0));
  std::vector<uint8_t> data;
  std::string msg;
  ASSERT_TRUE(sim.readTag(0, "E0070000000000A1", 0, 0, &data, &msg)) << msg;
  EXPECT_EQ(data.size(), 256u);  // 2048 bit
  EXPECT_TRUE(std::all_of(data.begin(), data.end(), [](uint8_t b) { return b == 0; }));
  int written = 0;
  ASSERT_TRUE(sim.writeTag(0, "E0070000000000A1", 8, {1, 2, 3, 4, 5}, &written, &msg)) << msg;
  EXPECT_EQ(written, 8);  // padded to whole 4-byte blocks
  ASSERT_TRUE(sim.readTag(0, "E0070000000000A1", 8, 8, &data, &msg));
  EXPECT_EQ(data, (std::vector<uint8_t>{1, 2, 3, 4, 5, 0, 0, 0}));
  EXPECT_FALSE(sim.writeTag(0, "E0070000000000A1", 6, {1}, &written, &msg));                // not block aligned
  EXPECT_FALSE(sim.writeTag(0, "E0070000000000A1", 252, {1, 2, 3, 4, 5}, &written, &msg));  // past the end
  EXPECT_FALSE(sim.readTag(0, "E0070000000000A2", 0, 4, &data, &msg));                      // out of reach
  EXPECT_NE(msg.find("out of reader range"), std::string::npos);
  EXPECT_FALSE(sim.readTag(0, "E00700000000FFFF", 0, 4, &data, &msg));  // no such tag
}

TEST(Rfid, ReleaserDropsTagsThatTheAgentThenDetects) {
  Scenario s = base(30.0);
  AgentSpec a = agent("zerg1", AgentSpec::ZERG, 1.0, 2.5, 0.0);
  a.route = {{9.0, 2.5}};
  a.tags_in_releaser = 3;
  a.tag_drop_distance = 2.0;
  s.agents.push_back(a);
  Simulator sim(s, room(10.0, 5.0));
  Recorder r;
  run(sim, r);
  ASSERT_EQ(r.drops.size(), 3u);  // at 0, 2 and 4 m; then the releaser is empty
  EXPECT_EQ(sim.tagsRemaining(0), 0);
  EXPECT_EQ(r.drops[0].uid.size(), 16u);
  EXPECT_NEAR(r.drops[1].x - r.drops[0].x, 2.0, 0.05);
  EXPECT_FALSE(sim.deployTag(0).success);
  bool self = false;
  for (const RfidOut& o : r.rfids) self = self || (o.uid == r.drops[1].uid && o.self_deployed);
  EXPECT_TRUE(self);
}

TEST(Radio, WallsAttenuateAndRangeCuts) {
  Scenario s = base(1.0);
  s.radio.wall_attenuation_db = 10.0;
  s.has_station = true;
  s.station_x = 1.0;
  s.station_y = 2.5;
  s.agents.push_back(agent("a", AgentSpec::PEDESTRIAN, 4.0, 2.5, 0.0));  // same side as the station
  s.agents.push_back(agent("b", AgentSpec::PEDESTRIAN, 7.0, 2.5, 0.0));  // behind the wall
  OccupancyMap m = room(10.0, 5.0);
  for (int j = 0; j < m.height(); ++j) m.setCell(110, j, OccupancyMap::OCCUPIED);  // wall at x = 5.5
  Simulator sim(s, m);
  Recorder r;
  sim.step(r);
  // Run until the first radio output.
  while (r.radios.empty()) sim.step(r);
  const auto& links = r.radios.front();
  ASSERT_EQ(links.size(), 3u);  // station-a, station-b, a-b
  const RadioLinkOut& sa = links[0];
  const RadioLinkOut& sb = links[1];
  EXPECT_EQ(sa.walls, 0);
  EXPECT_EQ(sb.walls, 1);
  const double free_space_b = 20.0 - 40.0 - 20.0 * std::log10(6.0);
  EXPECT_NEAR(sb.signal_dbm, free_space_b - 10.0, 1e-9);
  EXPECT_TRUE(sa.connected);
  s.radio.max_range = 4.0;
  Simulator far(s, m);
  Recorder r2;
  while (r2.radios.empty()) far.step(r2);
  EXPECT_FALSE(r2.radios.front()[1].connected);  // 6 m > 4 m
}

TEST(Determinism, SameSeedSameOutputsOtherSeedOther) {
  auto fingerprint = [](uint64_t seed) {
    Scenario s = base(5.0);
    s.seed = seed;
    AgentSpec a = agent("zerg1", AgentSpec::ZERG, 1.0, 1.0, 0.0);
    a.route = {{6.0, 3.0}};
    s.agents.push_back(a);
    s.agents.push_back(agent("responder1", AgentSpec::PEDESTRIAN, 2.0, 4.0, 0.0));
    Simulator sim(s, room(8.0, 5.0));
    Recorder r;
    run(sim, r);
    double h = 0.0;
    for (const auto& sc : r.scans)
      for (size_t k = 0; k < sc.ranges.size(); ++k)
        if (std::isfinite(sc.ranges[k])) h += sc.ranges[k] * (k + 1);
    for (const auto& i : r.imus) h += i.yaw + i.accel[2];
    for (const auto& w : r.wheels_out) h += w.ticks[0] + w.ticks[3];
    return h;
  };
  EXPECT_EQ(fingerprint(3), fingerprint(3));
  EXPECT_NE(fingerprint(3), fingerprint(4));
}

TEST(Camera, VictimIsHotAndSkinColouredUnlessBehindAWall) {
  Scenario s = base(0.1);
  s.camera.enabled = true;
  VictimSpec v;
  v.x = 4.0;
  v.y = 2.5;
  v.motion = false;
  s.victims.push_back(v);
  s.agents.push_back(agent("zerg1", AgentSpec::ZERG, 1.0, 2.5, 0.0));
  OccupancyMap m = room(10.0, 5.0);
  Simulator sim(s, m);
  std::vector<uint8_t> tl, cl;
  const ImageOut th = sim.renderThermal(0, &tl);
  ASSERT_EQ(th.data.size(), 160u * 120u);
  ASSERT_EQ(tl.size(), th.data.size());
  const int hot = std::count_if(th.data.begin(), th.data.end(), [](uint8_t p) { return p > 150; });  // > 33.5 C
  EXPECT_GT(hot, 50);
  int hot_off_body = 0;
  for (size_t k = 0; k < th.data.size(); ++k) hot_off_body += th.data[k] > 150 && tl[k] != LABEL_HUMAN;
  EXPECT_LT(hot_off_body, hot / 5);  // the heat is on the body (blur spills a little)
  const ImageOut col = sim.renderColor(0, &cl);
  int skin = 0, human = 0;
  for (size_t k = 0; k < cl.size(); ++k) {
    const uint8_t* p = &col.data[3 * k];
    human += cl[k] == LABEL_HUMAN;
    skin += cl[k] == LABEL_HUMAN && p[2] > p[1] && p[1] > p[0] && p[2] - p[0] > 60;  // R > G > B: skin tones
  }
  EXPECT_GT(human, 2000);
  EXPECT_GT(skin, 100);
  for (int j = 0; j < m.height(); ++j) m.setCell(50, j, OccupancyMap::OCCUPIED);  // a wall at x = 2.5 hides it
  Simulator hidden(s, m);
  std::vector<uint8_t> hl;
  const ImageOut th2 = hidden.renderThermal(0, &hl);
  EXPECT_EQ(std::count_if(th2.data.begin(), th2.data.end(), [](uint8_t p) { return p > 150; }), 0);
  EXPECT_EQ(std::count(hl.begin(), hl.end(), LABEL_HUMAN), 0);
}

TEST(Camera, LyingOccludedVictimAndFakesAreLabelled) {
  Scenario s = base(0.1);
  s.camera.enabled = true;
  s.agents.push_back(agent("zerg1", AgentSpec::ZERG, 1.0, 2.5, 0.0));
  OccupancyMap m = room(10.0, 5.0);
  // Extent of the human pixels in the colour image.
  auto humanBox = [&](const Scenario& sc, int* w, int* h, int* n) {
    Simulator sim(sc, m);
    std::vector<uint8_t> l;
    const ImageOut c = sim.renderColor(0, &l);
    int u0 = c.width, u1 = -1, v0 = c.height, v1 = -1;
    *n = 0;
    for (int v = 0; v < c.height; ++v)
      for (int u = 0; u < c.width; ++u)
        if (l[v * c.width + u] == LABEL_HUMAN)
          u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v), ++*n;
    *w = u1 - u0 + 1, *h = v1 - v0 + 1;
  };
  VictimSpec v;
  v.x = 3.5, v.y = 2.5;
  s.victims = {v};
  int w_up, h_up, n_up, w_ly, h_ly, n_ly, w_oc, h_oc, n_oc;
  humanBox(s, &w_up, &h_up, &n_up);
  s.victims[0].angle = M_PI / 2;  // lying
  humanBox(s, &w_ly, &h_ly, &n_ly);
  s.victims[0].occlusion = 0.5;
  humanBox(s, &w_oc, &h_oc, &n_oc);
  EXPECT_GT(h_up, w_up);  // sitting: taller than wide
  EXPECT_GT(w_ly, h_ly);  // lying: wider than tall
  EXPECT_NEAR(n_ly, n_up, 0.1 * n_up);
  EXPECT_LT(n_oc, 0.75 * n_ly);  // half the height behind rubble
  EXPECT_GT(n_oc, 0.2 * n_ly);
  // A printed face: labelled fake, cold. A radiator: labelled fake, hot.
  s.victims.clear();
  FakeSpec poster;
  poster.type = FakeSpec::FACE;
  poster.x = 3.0, poster.y = 2.2;
  FakeSpec radiator;
  radiator.type = FakeSpec::HEAT;
  radiator.x = 3.0, radiator.y = 2.9;
  s.fakes = {poster};
  Simulator sp(s, m);
  std::vector<uint8_t> lc, lt;
  sp.renderColor(0, &lc);
  const ImageOut tp = sp.renderThermal(0, &lt);
  EXPECT_GT(std::count(lc.begin(), lc.end(), LABEL_FAKE), 200);
  EXPECT_EQ(std::count(lc.begin(), lc.end(), LABEL_HUMAN), 0);
  EXPECT_EQ(std::count_if(tp.data.begin(), tp.data.end(), [](uint8_t p) { return p > 140; }), 0);
  s.fakes = {radiator};
  Simulator sr(s, m);
  const ImageOut tr = sr.renderThermal(0, &lt);
  EXPECT_GT(std::count_if(tr.data.begin(), tr.data.end(), [](uint8_t p) { return p > 200; }), 50);  // > 41 C
}

TEST(Lurker, RelayCommandsDriveTracksAndFlippers) {
  Scenario s = base(3.0);
  AgentSpec a = agent("lurker1", AgentSpec::LURKER, 2.0, 2.5, 0.0);
  a.speed = 0.25;
  a.max_acceleration = 100.0;  // relays switch the full speed on and off (almost) at once
  s.agents.push_back(a);
  Simulator sim(s, room(10.0, 5.0));
  struct Flippers : SimSink {
    LurkerStateOut last;
    void lurker(const LurkerStateOut& o) override { last = o; }
  } r;
  // Both tracks forward for 1 s, front flipper raising: 0.25 m ahead, flipper at 0.5 rad.
  sim.commandLurker(0, 1, 1, 1, 0, 1.0);
  for (int k = 0; k < 100; ++k) sim.step(r);
  EXPECT_NEAR(sim.agentTruth(0).pose.x, 2.25, 0.01);
  EXPECT_NEAR(r.last.front_flipper, 0.5, 0.02);
  EXPECT_EQ(r.last.left_track, 1);
  // Opposite tracks: turn on the spot at 2 v / B.
  sim.commandLurker(0, -1, 1, 0, 0, 1.0);
  const double yaw0 = sim.agentTruth(0).pose.yaw, x0 = sim.agentTruth(0).pose.x;
  for (int k = 0; k < 50; ++k) sim.step(r);
  EXPECT_NEAR(sim.agentTruth(0).pose.yaw - yaw0, 0.5 * 2.0 * 0.25 / s.noise.wheel_base, 0.02);
  EXPECT_NEAR(sim.agentTruth(0).pose.x, x0, 1e-3);
  EXPECT_NEAR(r.last.front_flipper, 0.5, 0.02);  // held
}
