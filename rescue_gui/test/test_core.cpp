#include <gtest/gtest.h>

#include <cmath>

#include "rescue_gui/hud.h"
#include "rescue_gui/map_tools.h"
#include "rescue_gui/operator.h"
#include "rescue_gui/team.h"
#include "rescue_gui/victims.h"

using namespace rescue_gui;

TEST(Team, AgesStalenessDistanceAndLost) {
  Team team;  // stale after 2 s, lost after 10 s, jumps over 2 m add no distance
  team.addAgent("zerg1", kindFromType("zerg"));
  team.addAgent("responder1", kindFromType("pedestrian"));
  EXPECT_EQ(team.names(), (std::vector<std::string>{"zerg1", "responder1"}));
  EXPECT_EQ(team.find("responder1")->kind, AgentKind::RESPONDER);
  EXPECT_TRUE(std::isinf(team.age("zerg1", 5.0)));
  EXPECT_EQ(team.displayedMode("zerg1", 5.0), AgentMode::LOST);  // never heard
  EXPECT_TRUE(team.position("zerg1", 10.0, 0.0, 0.0));
  EXPECT_TRUE(team.position("zerg1", 11.0, 3.0, 4.0));  // 5 m jump: a relocalisation, not travel
  EXPECT_TRUE(team.position("zerg1", 12.0, 3.0, 5.5));  // 1.5 m
  EXPECT_TRUE(team.position("zerg1", 12.5, 4.2, 5.5));  // 1.2 m
  EXPECT_NEAR(team.find("zerg1")->distance_m, 2.7, 1e-12);
  EXPECT_FALSE(team.position("zerg1", 13.0, NAN, 0.0));  // refused, and not a sign of life either
  EXPECT_NEAR(team.age("zerg1", 14.0), 1.5, 1e-12);
  EXPECT_FALSE(team.stale("zerg1", 14.5));
  EXPECT_TRUE(team.stale("zerg1", 14.6));
  EXPECT_EQ(team.displayedMode("zerg1", 22.0), AgentMode::EXPLORING);
  EXPECT_EQ(team.displayedMode("zerg1", 22.6), AgentMode::LOST);
  EXPECT_TRUE(team.setMode("zerg1", AgentMode::TELEOPERATED));
  EXPECT_FALSE(team.setMode("zerg1", AgentMode::LOST));  // LOST is shown, never set
  EXPECT_TRUE(team.battery("zerg1", 20.0, 23.9));
  EXPECT_TRUE(team.tagsLeft("zerg1", 20.0, 17));
  EXPECT_FALSE(team.tagsLeft("nobody", 20.0, 3));
  EXPECT_EQ(modeName(team.displayedMode("zerg1", 21.0)), "teleoperated");
  EXPECT_EQ(team.find("zerg1")->tags_left, 17);
}

TEST(Hud, LayerKeysSettingsRoundTripAndMalformedConfig) {
  EXPECT_EQ(layerForKey('1'), HUD_RANGE_RING);
  EXPECT_EQ(layerForKey('0'), HUD_THERMAL);
  EXPECT_EQ(layerForKey('x'), -1);
  HudSettings s;
  s.toggle(HUD_COMPASS);
  s.setAlpha(HUD_BATTERY, 0.35);
  s.setAlpha(HUD_LINK, 7.0);  // clamped to 1
  const std::string text = s.serialize();
  EXPECT_EQ(text.substr(0, 11), "1101111111;");
  HudSettings t;
  ASSERT_TRUE(t.parse(text));
  EXPECT_FALSE(t.visible[HUD_COMPASS]);
  EXPECT_NEAR(t.alpha[HUD_BATTERY], 0.35, 1e-9);
  EXPECT_NEAR(t.alpha[HUD_LINK], 1.0, 1e-9);
  for (const char* bad : {"", "11;0.5", "110111111x;0.8,0.8,0.8,0.8,0.8,0.8,0.8,0.8,0.8,0.8", "1111111111;0.8,0.8",
                          "1111111111;0.8,0.8,0.8,0.8,0.8,0.8,0.8,0.8,0.8,abc"}) {
    HudSettings u = t;
    EXPECT_FALSE(u.parse(bad)) << bad;
    EXPECT_EQ(u.serialize(), t.serialize()) << bad;  // unchanged
  }
}

TEST(Hud, RangeRingPutsAheadUpAndLeftLeft) {
  // Bearings -90 deg (right), 0 (ahead), +90 deg (left): no return, 2 m, 4 m; 4 m fills the 80 px radius.
  const std::vector<float> r = {INFINITY, 2.0f, 4.0f};
  const auto p = rangeRing(r, -M_PI / 2, M_PI / 2, 0.1, 30.0, 4.0, 100.0, 100.0, 80.0);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_FALSE(p[0].valid);  // no return: at the rim, to the right
  EXPECT_NEAR(p[0].x, 180.0, 1e-9);
  EXPECT_NEAR(p[0].y, 100.0, 1e-9);
  EXPECT_TRUE(p[1].valid);
  EXPECT_NEAR(p[1].x, 100.0, 1e-9);  // ahead: straight up, half the radius
  EXPECT_NEAR(p[1].y, 60.0, 1e-9);
  EXPECT_NEAR(p[2].x, 20.0, 1e-9);  // left: to the left, at the rim
  EXPECT_NEAR(p[2].y, 100.0, 1e-9);
  EXPECT_TRUE(rangeRing(r, 0.0, 0.1, 0.1, 30.0, 0.0, 0, 0, 10).empty());  // no display range: nothing
}

TEST(Hud, HorizonAndBattery) {
  const double fov = 2.0 * std::atan(0.5);  // f = h
  Line l = horizon(0.0, 0.0, 320, 240, fov);
  EXPECT_NEAR(l.y0, 120.0, 1e-9);
  EXPECT_NEAR(l.y1, 120.0, 1e-9);
  EXPECT_NEAR(l.x1 - l.x0, 320.0, 1e-9);
  l = horizon(0.0, std::atan(0.25), 320, 240, fov);  // nose down: horizon up by f * 0.25 = 60 px
  EXPECT_NEAR(l.y0, 60.0, 1e-9);
  l = horizon(M_PI / 6, 0.0, 320, 240, fov);  // right side down: the horizon rises to the right
  EXPECT_LT(l.y1, l.y0);
  EXPECT_NEAR(std::atan2(l.y0 - l.y1, l.x1 - l.x0), M_PI / 6, 1e-9);
  EXPECT_NEAR(batteryFraction(24.0, 22.0, 26.0), 0.5, 1e-12);
  EXPECT_EQ(batteryFraction(30.0, 22.0, 26.0), 1.0);
  EXPECT_TRUE(std::isnan(batteryFraction(NAN, 22.0, 26.0)));
}

TEST(Operator, NothingDrivesWithoutTheDeadManAndStaleKeysStop) {
  KeyTeleop k;  // 0.3 m/s, 0.6 rad/s, keys stale after 0.5 s
  k.press(DriveKey::FORWARD, 0.0);
  EXPECT_TRUE(k.command(0.1).isZero());
  k.press(DriveKey::DEADMAN, 0.1);
  k.press(DriveKey::LEFT, 0.1);
  Velocity v = k.command(0.2);
  EXPECT_NEAR(v.linear, 0.3, 1e-12);
  EXPECT_NEAR(v.angular, 0.6, 1e-12);
  k.press(DriveKey::RIGHT, 0.3);  // left and right cancel
  EXPECT_NEAR(k.command(0.35).angular, 0.0, 1e-12);
  // The forward key was last seen at 0.0 (no auto-repeat, focus lost): stale at 0.51.
  EXPECT_NEAR(k.command(0.51).linear, 0.0, 1e-12);
  k.press(DriveKey::FORWARD, 0.55);
  EXPECT_NEAR(k.command(0.56).linear, 0.3, 1e-12);
  k.release(DriveKey::DEADMAN, 0.6);
  EXPECT_TRUE(k.command(0.6).isZero());
}

TEST(Operator, APadThatVanishesOrIsHeldThroughASwitchDoesNotDrive) {
  PadTeleop pad(0.5);
  Velocity go;
  go.linear = 0.4, go.angular = -0.2;
  EXPECT_TRUE(pad.command(0.0).isZero());  // never seen
  pad.update(false, go, 0.0);              // stick pushed, dead man not held
  EXPECT_TRUE(pad.command(0.1).isZero());
  pad.update(true, go, 0.2);
  EXPECT_NEAR(pad.command(0.3).linear, 0.4, 1e-12);
  EXPECT_NEAR(pad.command(0.7).angular, -0.2, 1e-12);  // 0.5 s after the last message: still fresh
  EXPECT_TRUE(pad.command(0.71).isZero());             // then the pad has vanished: released
  EXPECT_FALSE(pad.present(0.71));
  // Held through a switch of robot: nothing until the dead man is let go once.
  pad.update(true, go, 1.0);
  pad.release();
  pad.update(true, go, 1.05);
  EXPECT_TRUE(pad.command(1.1).isZero());
  pad.update(false, go, 1.15);
  pad.update(true, go, 1.2);
  EXPECT_NEAR(pad.command(1.25).linear, 0.4, 1e-12);
  // Not held at the switch: the next press drives at once.
  pad.update(false, go, 1.3);
  pad.release();
  pad.update(true, go, 1.35);
  EXPECT_NEAR(pad.command(1.4).linear, 0.4, 1e-12);
  // The keys override the pad while they drive.
  Velocity keys;
  EXPECT_NEAR(operatorCommand(keys, go).linear, 0.4, 1e-12);
  keys.linear = 0.3;
  EXPECT_NEAR(operatorCommand(keys, go).linear, 0.3, 1e-12);
  EXPECT_NEAR(operatorCommand(keys, go).angular, 0.0, 1e-12);
}

TEST(Operator, SwitchingStopsThePreviousRobotAndReleaseSendsOneZero) {
  DriveSelector d;
  EXPECT_TRUE(d.select("zerg1").empty());
  Velocity go;
  go.linear = 0.3;
  auto o = d.tick(go, false);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].robot, "zerg1");
  o = d.select("lurker1");
  ASSERT_EQ(o.size(), 1u);  // zerg1 is told to stop, once
  EXPECT_EQ(o[0].robot, "zerg1");
  EXPECT_TRUE(o[0].velocity.isZero());
  o = d.tick(go, false);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].robot, "lurker1");
  o = d.tick(Velocity(), false);  // keys released: one zero
  ASSERT_EQ(o.size(), 1u);
  EXPECT_TRUE(o[0].velocity.isZero());
  EXPECT_TRUE(d.tick(Velocity(), false).empty());  // then nothing: autonomy may drive
  EXPECT_TRUE(d.tick(go, true).empty());           // e-stop engaged: the keys do not drive
}

TEST(Operator, EstopZeroesEveryRobotAndStopsEachOnce) {
  Estop e;
  const std::vector<std::string> robots = {"zerg1", "zerg2", "lurker1"};
  EXPECT_TRUE(e.zeroTargets(robots).empty());
  e.engage();
  EXPECT_EQ(e.zeroTargets(robots), robots);
  EXPECT_EQ(e.stopTargets(robots), robots);
  EXPECT_TRUE(e.stopTargets(robots).empty());
  EXPECT_EQ(e.zeroTargets(robots), robots);  // zeros go on every tick
  e.release();
  EXPECT_TRUE(e.zeroTargets(robots).empty());
  e.engage();
  EXPECT_EQ(e.stopTargets(robots).size(), 3u);  // a new e-stop tells them again
}

TEST(Operator, LurkerTracksFromVelocity) {
  auto tracks = [](double lin, double ang) {
    Velocity v;
    v.linear = lin, v.angular = ang;
    const TrackRelays t = lurkerTracks(v);
    return std::make_pair(t.left, t.right);
  };
  EXPECT_EQ(tracks(0.3, 0.0), std::make_pair(1, 1));
  EXPECT_EQ(tracks(-0.3, 0.0), std::make_pair(-1, -1));
  EXPECT_EQ(tracks(0.0, 0.6), std::make_pair(-1, 1));  // turn left in place
  EXPECT_EQ(tracks(0.3, 0.6), std::make_pair(0, 1));   // ahead and left: the right track only
  EXPECT_EQ(tracks(0.3, -0.6), std::make_pair(1, 0));
  EXPECT_EQ(tracks(0.0, 0.0), std::make_pair(0, 0));
}

TEST(Operator, HighLevelCommandsPerKind) {
  HighLevel h;
  std::string why;
  ASSERT_TRUE(highLevelFor(Command::CLIMB_STAIRS, AgentKind::LURKER, &h, &why));
  EXPECT_EQ(h.type, 1);
  EXPECT_EQ(h.behavior, "climb_stairs");
  EXPECT_FALSE(highLevelFor(Command::CLIMB_STAIRS, AgentKind::ZERG, &h, &why));
  EXPECT_NE(why.find("only a Lurker"), std::string::npos);
  EXPECT_FALSE(highLevelFor(Command::EXPLORE, AgentKind::RESPONDER, &h, &why));
  ASSERT_TRUE(highLevelFor(Command::STOP, AgentKind::ZERG, &h, &why));
  EXPECT_EQ(h.type, 2);
  ASSERT_TRUE(highLevelFor(Command::GOTO, AgentKind::ZERG, &h, &why));
  EXPECT_EQ(h.type, 0);
  EXPECT_EQ(commandTopics("lurker1", AgentKind::LURKER).lurker_cmd, "/lurker1/lurker_cmd");
  EXPECT_EQ(commandTopics("zerg1", AgentKind::ZERG).lurker_cmd, "");
}

TEST(Victims, SelectionSurvivesUpdatesAndClicksFindCrosses) {
  VictimListModel m;
  VictimItem a, b;
  a.id = 3, a.x = 10.0, a.y = 5.0, a.confidence = 0.92, a.agents = {"zerg1", "lurker1"};
  b.id = 1, b.x = 20.0, b.y = 5.0, b.state = 1;
  m.update({a, b});
  EXPECT_EQ(m.items()[0].id, 1u);  // by id
  EXPECT_TRUE(m.select(3));
  EXPECT_FALSE(m.select(9));
  EXPECT_EQ(m.selected()->id, 3u);
  EXPECT_EQ(VictimListModel::label(a), "#3 pending 0.92 zerg1, lurker1");
  a.state = 2;
  m.update({b, a});
  ASSERT_NE(m.selected(), nullptr);
  EXPECT_EQ(m.selected()->state, 2);  // the same victim, its new state
  EXPECT_EQ(m.nearest(10.4, 5.3, 1.0), 3u);
  EXPECT_EQ(m.nearest(15.0, 5.0, 1.0), 0u);
  EXPECT_EQ(m.count(2), 1);
  m.update({b});
  EXPECT_EQ(m.selected(), nullptr);  // it left the list
}

TEST(MapTools, AlignedStartTranslatesOrTurnsAboutThePivot) {
  const Eigen::Vector3d start(1.0, 1.0, 0.5);
  Eigen::Vector3d s = alignedStart(start, {3.0, 2.0}, {6.0, 4.0}, false, Eigen::Vector2d::Zero());
  EXPECT_NEAR(s.x(), 4.0, 1e-12);
  EXPECT_NEAR(s.y(), 3.0, 1e-12);
  EXPECT_NEAR(s.z(), 0.5, 1e-12);
  // A quarter turn about (3, 1): the drag sweeps from east of the pivot to north of it. The start at (1, 1), 2 m
  // west, goes 2 m south: (3, -1), its heading + 90 degrees.
  s = alignedStart(start, {5.0, 1.0}, {3.0, 4.0}, true, {3.0, 1.0});
  EXPECT_NEAR(s.x(), 3.0, 1e-12);
  EXPECT_NEAR(s.y(), -1.0, 1e-12);
  EXPECT_NEAR(s.z(), 0.5 + M_PI / 2, 1e-12);
}
