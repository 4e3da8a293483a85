// RoboGui, IncidentCommander and the Assign target tool inside a real rviz VisualizationFrame (under Xvfb, see
// gui_interaction.test), driven with QTest as an operator would. Asserted:
// - e-stop (Esc on RoboGui): every robot's cmd_vel (and the Lurker's lurker_cmd) gets a zero command published in
//   the event that handled the key, before the next control tick, each robot one STOP; the keys do not drive then;
// - driving: Space + W drives the selected robot at the configured speed; switching robots sends the previous one a
//   zero and nothing after it; releasing the dead-man key sends one zero;
// - the joypad (/operator/joy) drives the selected robot; held through a switch it does not start the next one;
//   when it vanishes mid-drive the robot gets one zero within the pad's timeout and nothing after it;
// - HUD pixels: a wall 2 m ahead in the scan shows as green returns above the ring's centre, toggling layer 1
//   removes them; an image of an unexpected encoding is refused with the reason; a silent robot is greyed;
// - victims: a VictimList shows in the list with its crop; Confirm calls ReviewVictim with the victim's id; with the
//   service gone, the review fails with a visible message while the GUI keeps processing events;
// - the target tool: a click on the map sends the selected robot GOTO_POSE with the clicked map coordinates; a click
//   outside the station's global grid or on a cell of it nobody has seen sends nothing and the panel says why;
// - the registry's red crosses appear where the map puts them;
// - the map editing tool: a drag sends EditMap ADD with the dragged rectangle in the map (blocked; Shift: free), a
//   right click inside an annotation sends REMOVE with its id, and with no store the tool says so;
// - the map alignment tool: a drag moves the selected robot's entry pose (from the station's graph) by the drag.
#include <gtest/gtest.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QScreen>
#include <QTest>
#include <QWindow>
#include <cmath>
#include <functional>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <rescue_msgs/EditMap.h>
#include <rescue_msgs/HighLevelCommand.h>
#include <rescue_msgs/MapAlignment.h>
#include <rescue_msgs/MapAnnotationArray.h>
#include <rescue_msgs/RfidGraph.h>
#include <rescue_msgs/LurkerCommand.h>
#include <rescue_msgs/ReviewVictim.h>
#include <rescue_msgs/VictimList.h>
#include <rviz/render_panel.h>
#include <rviz/tool_manager.h>
#include <rviz/visualization_frame.h>
#include <rviz/visualization_manager.h>
#include <sensor_msgs/Joy.h>
#include <sensor_msgs/LaserScan.h>
#include <visualization_msgs/MarkerArray.h>

#include "edit_map_tool.h"
#include "incident_commander_panel.h"
#include "operator_selection.h"
#include "robo_gui_panel.h"

using namespace rescue_gui;

namespace {

rviz::VisualizationFrame* g_frame = nullptr;

// Qt events and ROS callbacks for a while, or until cond() holds.
bool spinUntil(const std::function<bool()>& cond, int ms) {
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < ms) {
    QApplication::processEvents(QEventLoop::AllEvents, 10);
    ros::spinOnce();
    if (cond && cond()) return true;
    QTest::qWait(5);
  }
  return cond ? cond() : true;
}

template <typename P>
P* panel() {
  P* p = g_frame->findChild<P*>();
  EXPECT_NE(p, nullptr);
  return p;
}

struct TwistLog {
  std::vector<geometry_msgs::Twist> got;
  void cb(const geometry_msgs::TwistConstPtr& m) { got.push_back(*m); }
};

}  // namespace

class Gui : public ::testing::Test {
 protected:
  ros::NodeHandle nh;
};

TEST_F(Gui, EstopZeroesEveryRobotAtOnce) {
  RoboGuiPanel* robo = panel<RoboGuiPanel>();
  ASSERT_TRUE(robo);
  std::map<std::string, TwistLog> logs;
  std::vector<ros::Subscriber> subs;
  for (const char* r : {"zerg1", "lurker1", "zerg2"})
    subs.push_back(nh.subscribe(std::string("/") + r + "/cmd_vel", 50, &TwistLog::cb, &logs[r]));
  std::vector<rescue_msgs::LurkerCommand> lurker;
  subs.push_back(nh.subscribe<rescue_msgs::LurkerCommand>(
      "/lurker1/lurker_cmd", 50, [&](const rescue_msgs::LurkerCommandConstPtr& m) { lurker.push_back(*m); }));
  std::vector<rescue_msgs::HighLevelCommand> stops;
  for (const char* r : {"zerg1", "lurker1", "zerg2"})
    subs.push_back(nh.subscribe<rescue_msgs::HighLevelCommand>(
        std::string("/") + r + "/high_level_command", 10,
        [&](const rescue_msgs::HighLevelCommandConstPtr& m) { stops.push_back(*m); }));
  spinUntil(
      [&] {
        return subs[0].getNumPublishers() > 0 && subs[2].getNumPublishers() > 0 && subs[3].getNumPublishers() > 0;
      },
      5000);
  for (auto& kv : logs) kv.second.got.clear();
  lurker.clear();
  robo->setFocus();
  const long sent = robo->commandsSent();
  QTest::keyClick(robo, Qt::Key_Escape);
  // Published while the key was handled, before the event loop could run a control tick: a zero to each robot.
  EXPECT_GE(robo->commandsSent(), sent + 3);
  EXPECT_TRUE(robo->estopEngaged());
  spinUntil(
      [&] {
        for (auto& kv : logs)
          if (kv.second.got.empty()) return false;
        return !lurker.empty();
      },
      2000);
  for (auto& kv : logs) {
    EXPECT_FALSE(kv.second.got.empty()) << kv.first << " got no zero with the e-stop";
    if (kv.second.got.empty()) continue;
    EXPECT_EQ(kv.second.got.back().linear.x, 0.0);
    EXPECT_EQ(kv.second.got.back().angular.z, 0.0);
  }
  EXPECT_FALSE(lurker.empty());
  if (!lurker.empty()) EXPECT_EQ(lurker.back().left_track, 0);
  spinUntil([&] { return stops.size() >= 3; }, 2000);
  EXPECT_EQ(stops.size(), 3u);
  for (const auto& s : stops) EXPECT_EQ(s.type, rescue_msgs::HighLevelCommand::STOP);
  // The zeros go on while engaged, and the keys do not drive.
  const size_t before = logs["zerg2"].got.size();
  QTest::keyPress(robo, Qt::Key_Space);
  QTest::keyPress(robo, Qt::Key_W);
  spinUntil(nullptr, 300);
  EXPECT_GT(logs["zerg2"].got.size(), before + 2);
  for (const auto& kv : logs)
    for (const auto& t : kv.second.got) EXPECT_EQ(t.linear.x, 0.0) << kv.first;
  QTest::keyRelease(robo, Qt::Key_W);
  QTest::keyRelease(robo, Qt::Key_Space);
  QTest::keyClick(robo, Qt::Key_Escape, Qt::ShiftModifier);  // released
  EXPECT_FALSE(robo->estopEngaged());
  robo->setEstop(false);
}

TEST_F(Gui, DrivingAndSwitchingNeverLeavesARobotDriving) {
  RoboGuiPanel* robo = panel<RoboGuiPanel>();
  ASSERT_TRUE(robo);
  robo->setEstop(false);
  TwistLog z1, z2;
  auto s1 = nh.subscribe("/zerg1/cmd_vel", 100, &TwistLog::cb, &z1);
  auto s2 = nh.subscribe("/zerg2/cmd_vel", 100, &TwistLog::cb, &z2);
  ASSERT_TRUE(robo->selectRobot("zerg1"));
  spinUntil([&] { return s1.getNumPublishers() > 0 && s2.getNumPublishers() > 0; }, 5000);
  robo->setFocus();
  z1.got.clear();
  QTest::keyPress(robo, Qt::Key_Space);
  QTest::keyPress(robo, Qt::Key_W);
  ASSERT_TRUE(spinUntil([&] { return !z1.got.empty() && z1.got.back().linear.x > 0.0; }, 1000));
  EXPECT_NEAR(z1.got.back().linear.x, 0.3, 1e-9);
  // Switch while the keys are held: zerg1 gets a zero and then nothing; zerg2 is not driven by the old keys.
  ASSERT_TRUE(robo->selectRobot("zerg2"));
  EXPECT_EQ(robo->selectedRobot(), "zerg2");
  spinUntil(nullptr, 100);
  ASSERT_FALSE(z1.got.empty());
  EXPECT_EQ(z1.got.back().linear.x, 0.0);
  const size_t n1 = z1.got.size();
  spinUntil(nullptr, 400);
  EXPECT_EQ(z1.got.size(), n1) << "zerg1 still gets commands after the switch";
  for (const auto& t : z2.got) EXPECT_EQ(t.linear.x, 0.0);
  // Pressed again for zerg2, then the dead-man released: one zero, then nothing.
  QTest::keyPress(robo, Qt::Key_W);
  QTest::keyPress(robo, Qt::Key_Space);
  ASSERT_TRUE(spinUntil([&] { return !z2.got.empty() && z2.got.back().linear.x > 0.0; }, 1000));
  QTest::keyRelease(robo, Qt::Key_Space);
  ASSERT_TRUE(spinUntil([&] { return z2.got.back().linear.x == 0.0; }, 1000));
  const size_t n2 = z2.got.size();
  spinUntil(nullptr, 300);
  EXPECT_EQ(z2.got.size(), n2);
  QTest::keyRelease(robo, Qt::Key_W);
  ASSERT_TRUE(robo->selectRobot("zerg1"));
}

TEST_F(Gui, AJoypadDrivesTheSelectedRobotAndItsVanishingStopsIt) {
  RoboGuiPanel* robo = panel<RoboGuiPanel>();
  ASSERT_TRUE(robo);
  robo->setEstop(false);
  TwistLog z1, z2;
  auto s1 = nh.subscribe("/zerg1/cmd_vel", 200, &TwistLog::cb, &z1);
  auto s2 = nh.subscribe("/zerg2/cmd_vel", 200, &TwistLog::cb, &z2);
  ros::Publisher pad = nh.advertise<sensor_msgs::Joy>("/operator/joy", 10);
  ASSERT_TRUE(robo->selectRobot("zerg1"));
  spinUntil([&] { return s1.getNumPublishers() > 0 && pad.getNumSubscribers() > 0; }, 5000);
  // The teleop mapping of rescue_drivers/config/teleop.yaml (loaded into /rescue_gui/pad by the test's launch):
  // dead man button 4, axis 1 ahead at 0.5 m/s full scale, dead zone 0.1.
  sensor_msgs::Joy held;
  held.axes.assign(6, 0.f);
  held.buttons.assign(12, 0);
  held.axes[1] = 1.f;
  held.buttons[4] = 1;
  auto stream = [&](const sensor_msgs::Joy& j, int ms) {
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < ms) {
      pad.publish(j);
      spinUntil(nullptr, 50);
    }
  };
  z1.got.clear();
  stream(held, 400);
  ASSERT_FALSE(z1.got.empty()) << "the pad's dead man and stick drove nothing";
  EXPECT_NEAR(z1.got.back().linear.x, 0.5, 1e-6);
  // Held through a switch: zerg1 gets a zero and stops; zerg2 is not started by the held pad.
  ASSERT_TRUE(robo->selectRobot("zerg2"));
  z2.got.clear();
  stream(held, 300);
  EXPECT_EQ(z1.got.back().linear.x, 0.0);
  for (const auto& t : z2.got) EXPECT_EQ(t.linear.x, 0.0) << "a pad held through the switch drove the next robot";
  // Let go and pressed again: zerg2 drives. Then the pad vanishes mid-drive (no more messages, as when it is
  // unplugged and its driver dies): within the pad's 0.5 s timeout and a control tick, one zero and then nothing.
  sensor_msgs::Joy let_go = held;
  let_go.buttons[4] = 0;
  stream(let_go, 100);
  stream(held, 300);
  ASSERT_FALSE(z2.got.empty());
  ASSERT_NEAR(z2.got.back().linear.x, 0.5, 1e-6);
  QElapsedTimer vanished;
  vanished.start();
  ASSERT_TRUE(spinUntil([&] { return z2.got.back().linear.x == 0.0; }, 2000)) << "the robot drove on without its pad";
  EXPECT_LT(vanished.elapsed(), 900);
  const size_t n = z2.got.size();
  spinUntil(nullptr, 300);
  EXPECT_EQ(z2.got.size(), n) << "commands kept coming after the pad vanished";
  ASSERT_TRUE(robo->selectRobot("zerg1"));
}

TEST_F(Gui, HudShowsTheScanWhereItIsAndRefusesBadImages) {
  RoboGuiPanel* robo = panel<RoboGuiPanel>();
  ASSERT_TRUE(robo);
  ASSERT_TRUE(robo->selectRobot("zerg1"));
  auto scan_pub = nh.advertise<sensor_msgs::LaserScan>("/zerg1/scan", 2);
  auto img_pub = nh.advertise<sensor_msgs::Image>("/zerg1/camera_color/image_raw", 2);
  spinUntil([&] { return scan_pub.getNumSubscribers() > 0 && img_pub.getNumSubscribers() > 0; }, 5000);
  sensor_msgs::LaserScan s;  // a wall 2 m ahead over +-10 deg, nothing elsewhere
  s.angle_min = -M_PI / 2, s.angle_increment = M_PI / 180, s.range_min = 0.02, s.range_max = 5.6;
  for (int i = 0; i <= 180; ++i) s.ranges.push_back(std::abs(i - 90) <= 10 ? 2.0f : INFINITY);
  sensor_msgs::Image img;
  img.width = 320, img.height = 240, img.encoding = "bgr8", img.step = 960;
  img.data.assign(960 * 240, 40);
  HudView* hud = robo->hud();
  if (!hud->settings().visible[HUD_RANGE_RING]) hud->settings().toggle(HUD_RANGE_RING);
  auto greenAboveCentre = [&] {
    const QImage shot = hud->grab().toImage();
    const QRect r = hud->ringRect();
    const QPoint c = r.center();
    const int rho = int(r.width() / 2.0 * 2.0 / 4.0);  // 2 m of the 4 m ring
    int green = 0, elsewhere = 0;
    for (int y = r.top(); y <= r.bottom(); ++y)
      for (int x = r.left(); x <= r.right(); ++x) {
        const QColor q = shot.pixelColor(x, y);
        if (q.green() > 200 && q.red() < 80 && q.blue() < 80) {
          if (std::abs(x - c.x()) <= 12 && std::abs(y - (c.y() - rho)) <= 4)
            ++green;
          else
            ++elsewhere;
        }
      }
    return std::make_pair(green, elsewhere);
  };
  ASSERT_TRUE(spinUntil(
      [&] {
        scan_pub.publish(s);
        img_pub.publish(img);
        return hud->hasImage() && greenAboveCentre().first > 5;
      },
      5000));
  EXPECT_EQ(greenAboveCentre().second, 0) << "returns drawn where the scan has none";
  // '1' toggles the range ring off: no green left.
  robo->setFocus();
  QTest::keyClick(robo, Qt::Key_1);
  spinUntil(nullptr, 100);
  EXPECT_EQ(greenAboveCentre().first, 0);
  QTest::keyClick(robo, Qt::Key_1);
  // An image of an unexpected encoding: refused, the reason shown.
  img.encoding = "32FC1";
  ASSERT_TRUE(spinUntil(
      [&] {
        img_pub.publish(img);
        return hud->imageError().contains("unsupported image encoding '32FC1'");
      },
      3000));
  EXPECT_FALSE(hud->hasImage());
}

TEST_F(Gui, ASilentRobotIsGreyedWithinTwoSeconds) {
  IncidentCommanderPanel* ic = panel<IncidentCommanderPanel>();
  ASSERT_TRUE(ic);
  auto odom = nh.advertise<nav_msgs::Odometry>("/zerg2/odom", 2);
  spinUntil([&] { return odom.getNumSubscribers() > 0; }, 5000);
  QTableWidget* t = ic->teamTable();
  int row = -1;
  for (int r = 0; r < t->rowCount(); ++r)
    if (t->item(r, 0)->text() == "zerg2") row = r;
  ASSERT_GE(row, 0);
  nav_msgs::Odometry o;
  o.pose.pose.orientation.w = 1.0;
  ASSERT_TRUE(spinUntil(
      [&] {
        odom.publish(o);
        return t->item(row, 0)->foreground().color() == QColor(Qt::black);
      },
      3000));
  EXPECT_EQ(t->item(row, 2)->text(), "exploring");
  QElapsedTimer silent;
  silent.start();
  ASSERT_TRUE(spinUntil([&] { return t->item(row, 0)->foreground().color() == QColor(Qt::gray); }, 3500));
  EXPECT_GE(silent.elapsed(), 1500);  // not before it has been silent for about 2 s
}

TEST_F(Gui, ConfirmCallsReviewVictimAndAMissingServiceFailsVisibly) {
  IncidentCommanderPanel* ic = panel<IncidentCommanderPanel>();
  ASSERT_TRUE(ic);
  std::vector<rescue_msgs::ReviewVictim::Request> calls;
  ros::ServiceServer srv = nh.advertiseService<rescue_msgs::ReviewVictim::Request, rescue_msgs::ReviewVictim::Response>(
      "/station/review_victim", [&](rescue_msgs::ReviewVictim::Request& q, rescue_msgs::ReviewVictim::Response& a) {
        calls.push_back(q);
        a.success = true;
        a.message = "victim " + std::to_string(q.id) + " confirmed";
        return true;
      });
  auto list_pub = nh.advertise<rescue_msgs::VictimList>("/station/victims", 2, true);
  rescue_msgs::VictimList list;
  rescue_msgs::VictimReport v;
  v.id = 7, v.confidence = 0.9f, v.agents = {"zerg1"}, v.detections = 4;
  v.corrected.point.x = 7.0, v.corrected.point.y = 4.0;
  v.color.width = 8, v.color.height = 8, v.color.encoding = "bgr8", v.color.step = 24;
  v.color.data.assign(24 * 8, 200);
  list.victims.push_back(v);
  rescue_msgs::VictimReport w = v;  // a victim without crops
  w.id = 9, w.color = sensor_msgs::Image();
  list.victims.push_back(w);
  list_pub.publish(list);
  ASSERT_TRUE(spinUntil([&] { return ic->victimList()->count() == 2; }, 5000));
  EXPECT_TRUE(ic->victimList()->item(0)->text().startsWith("#7 pending 0.90 zerg1"));
  ic->victimList()->setCurrentRow(1);
  spinUntil(nullptr, 50);
  EXPECT_EQ(ic->colorCrop()->text(), "no colour crop");
  ic->victimList()->setCurrentRow(0);
  spinUntil(nullptr, 50);
  EXPECT_FALSE(ic->colorCrop()->pixmap() == nullptr || ic->colorCrop()->pixmap()->isNull());
  ASSERT_TRUE(ic->confirmButton()->isEnabled());
  QTest::mouseClick(ic->confirmButton(), Qt::LeftButton);
  ASSERT_TRUE(spinUntil([&] { return !calls.empty() && ic->statusLabel()->text() == "victim 7 confirmed"; }, 5000))
      << ic->statusLabel()->text().toStdString();
  EXPECT_EQ(calls[0].id, 7u);
  EXPECT_EQ(calls[0].action, rescue_msgs::ReviewVictim::Request::CONFIRM);
  // The registry goes away: the next review says so, and the GUI never stops processing events meanwhile.
  srv.shutdown();
  int ticks = 0;
  QTimer probe;
  QObject::connect(&probe, &QTimer::timeout, [&] { ++ticks; });
  probe.start(20);
  QTest::mouseClick(ic->discardButton(), Qt::LeftButton);
  ASSERT_TRUE(spinUntil([&] { return ic->statusLabel()->text().startsWith("review failed"); }, 6000));
  EXPECT_TRUE(ic->statusLabel()->text().contains("is not there")) << ic->statusLabel()->text().toStdString();
  EXPECT_GT(ticks, 50);  // about 2 s of waiting for the service, in which the event loop ran on
  EXPECT_TRUE(ic->confirmButton()->isEnabled());
}

TEST_F(Gui, AClickOnTheMapSendsTheSelectedRobotThere) {
  rviz::VisualizationManager* m = g_frame->getManager();
  rviz::ToolManager* tools = m->getToolManager();
  rviz::Tool* target = nullptr;
  for (int i = 0; i < tools->numTools(); ++i)
    if (tools->getTool(i)->getClassId() == "rescue_gui/AssignTarget") target = tools->getTool(i);
  ASSERT_NE(target, nullptr);
  tools->setCurrentTool(target);
  OperatorSelection::instance().setRobot("zerg2");
  std::vector<rescue_msgs::HighLevelCommand> got;
  auto sub = nh.subscribe<rescue_msgs::HighLevelCommand>(
      "/zerg2/high_level_command", 5, [&](const rescue_msgs::HighLevelCommandConstPtr& c) { got.push_back(*c); });
  // The station's map: 10 x 6 m from the origin at 0.5 m, unexplored west of x = 3 m.
  auto grid_pub = nh.advertise<nav_msgs::OccupancyGrid>("/station/global_grid", 1, true);
  nav_msgs::OccupancyGrid grid;
  grid.header.frame_id = "map";
  grid.info.resolution = 0.5f, grid.info.width = 20, grid.info.height = 12;
  grid.info.origin.orientation.w = 1.0;
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 20; ++i) grid.data.push_back(i < 6 ? -1 : 0);
  grid_pub.publish(grid);
  rviz::RenderPanel* view = m->getRenderPanel();
  spinUntil(nullptr, 500);
  // The view: 20 px/m centred on (5, 3). 60 px right and 40 px up of the centre is (8, 5).
  const QPoint click(view->width() / 2 + 60, view->height() / 2 - 40);
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, click);
  ASSERT_TRUE(spinUntil([&] { return !got.empty(); }, 5000)) << "no command from the click";
  EXPECT_EQ(got[0].type, rescue_msgs::HighLevelCommand::GOTO_POSE);
  EXPECT_EQ(got[0].robot, "zerg2");
  EXPECT_EQ(got[0].target.header.frame_id, "map");
  EXPECT_NEAR(got[0].target.pose.position.x, 8.0, 0.1);
  EXPECT_NEAR(got[0].target.pose.position.y, 5.0, 0.1);
  // Off the map: (12, 5) outside the grid, (2, 5) on an unexplored cell.
  IncidentCommanderPanel* ic = panel<IncidentCommanderPanel>();
  ASSERT_TRUE(ic);
  const QPoint centre(view->width() / 2, view->height() / 2);
  tools->setCurrentTool(target);  // the tool hands back to the default one after each click, as rviz's goal tool
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, centre + QPoint(140, -40));
  spinUntil(nullptr, 300);
  EXPECT_EQ(got.size(), 1u);
  EXPECT_TRUE(ic->statusLabel()->text().contains("outside the station's map"))
      << ic->statusLabel()->text().toStdString();
  tools->setCurrentTool(target);
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, centre + QPoint(-60, -40));
  spinUntil(nullptr, 300);
  EXPECT_EQ(got.size(), 1u);
  EXPECT_TRUE(ic->statusLabel()->text().contains("unexplored cell")) << ic->statusLabel()->text().toStdString();
  // No robot selected: nothing is sent.
  OperatorSelection::instance().setRobot("");
  tools->setCurrentTool(target);
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, click);
  spinUntil(nullptr, 300);
  EXPECT_EQ(got.size(), 1u);
  EXPECT_TRUE(ic->statusLabel()->text().contains("select a robot first")) << ic->statusLabel()->text().toStdString();
  tools->setCurrentTool(tools->getTool(0));
}

TEST_F(Gui, TheRegistrysCrossesAreWhereTheMapPutsThem) {
  rviz::RenderPanel* view = g_frame->getManager()->getRenderPanel();
  auto pub = nh.advertise<visualization_msgs::MarkerArray>("/station/victims/markers", 2, true);
  visualization_msgs::MarkerArray ma;
  visualization_msgs::Marker c;  // a red cross at (3, 4) as the registry draws one
  c.header.frame_id = "map";
  c.ns = "victims", c.id = 1, c.type = visualization_msgs::Marker::LINE_LIST, c.scale.x = 0.12;
  c.pose.orientation.w = 1.0, c.color.r = 1.0, c.color.a = 1.0;
  for (int k = 0; k < 2; ++k) {
    geometry_msgs::Point a, b;
    a.x = 3.0 - 0.4, a.y = 4.0 + (k ? 0.4 : -0.4), b.x = 3.0 + 0.4, b.y = 4.0 + (k ? -0.4 : 0.4);
    c.points.push_back(a), c.points.push_back(b);
  }
  ma.markers.push_back(c);
  pub.publish(ma);
  // (3, 4) is 40 px left of and 20 px above the view's centre at 20 px/m.
  auto redAt = [&](int dx, int dy) {
    const QPixmap px = QGuiApplication::primaryScreen()->grabWindow(view->winId());
    const QImage img = px.toImage();
    const QPoint p(view->width() / 2 + dx, view->height() / 2 + dy);
    int red = 0;
    for (int y = p.y() - 6; y <= p.y() + 6; ++y)
      for (int x = p.x() - 6; x <= p.x() + 6; ++x) {
        const QColor q = img.pixelColor(x, y);
        red += q.red() > 150 && q.green() < 80 && q.blue() < 80;
      }
    return red;
  };
  ASSERT_TRUE(spinUntil([&] { return redAt(-40, -20) > 5; }, 8000)) << "no red cross at (3, 4)";
  EXPECT_EQ(redAt(40, 20), 0) << "red where no victim is";
}

TEST_F(Gui, DraggingOnTheMapMarksAnAreaAndARightClickRemovesIt) {
  rviz::VisualizationManager* m = g_frame->getManager();
  rviz::ToolManager* tools = m->getToolManager();
  EditMapTool* tool = nullptr;
  for (int i = 0; i < tools->numTools(); ++i)
    if (tools->getTool(i)->getClassId() == "rescue_gui/EditMap") tool = dynamic_cast<EditMapTool*>(tools->getTool(i));
  ASSERT_NE(tool, nullptr);
  tools->setCurrentTool(tool);
  std::vector<rescue_msgs::EditMap::Request> calls;
  ros::ServiceServer srv = nh.advertiseService<rescue_msgs::EditMap::Request, rescue_msgs::EditMap::Response>(
      "/station/edit_map", [&](rescue_msgs::EditMap::Request& q, rescue_msgs::EditMap::Response& a) {
        calls.push_back(q);
        a.success = true;
        a.id = q.action == rescue_msgs::EditMap::Request::ADD ? 5 : q.annotation.id;
        return true;
      });
  rviz::RenderPanel* view = m->getRenderPanel();
  const QPoint c(view->width() / 2, view->height() / 2);
  // 20 px/m about (5, 3): from (-40, +20) px to (+20, -20) px is map (3, 2) to (6, 4).
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, c + QPoint(-40, 20));
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, c + QPoint(20, -20));
  ASSERT_TRUE(spinUntil([&] { return !calls.empty() && tool->lastResult() == "annotation 5: done"; }, 5000))
      << tool->lastResult().toStdString();
  const rescue_msgs::EditMap::Request add = calls[0];  // a copy: calls grows below
  EXPECT_EQ(add.action, rescue_msgs::EditMap::Request::ADD);
  EXPECT_EQ(add.annotation.type, rescue_msgs::MapAnnotation::BLOCKED);
  EXPECT_EQ(add.annotation.header.frame_id, "map");
  ASSERT_EQ(add.annotation.polygon.points.size(), 4u);
  EXPECT_NEAR(add.annotation.polygon.points[0].x, 3.0, 0.1);
  EXPECT_NEAR(add.annotation.polygon.points[0].y, 2.0, 0.1);
  EXPECT_NEAR(add.annotation.polygon.points[2].x, 6.0, 0.1);
  EXPECT_NEAR(add.annotation.polygon.points[2].y, 4.0, 0.1);
  QTest::mousePress(view, Qt::LeftButton, Qt::ShiftModifier, c + QPoint(-40, 20));
  QTest::mouseRelease(view, Qt::LeftButton, Qt::ShiftModifier, c + QPoint(20, -20));
  ASSERT_TRUE(spinUntil([&] { return calls.size() >= 2; }, 5000));
  EXPECT_EQ(calls[1].annotation.type, rescue_msgs::MapAnnotation::FREE);
  // The store lists annotation 5 over that rectangle: a right click inside removes it.
  auto list = nh.advertise<rescue_msgs::MapAnnotationArray>("/station/map_annotations", 1, true);
  rescue_msgs::MapAnnotationArray arr;
  arr.annotations.push_back(add.annotation);
  arr.annotations.back().id = 5;
  list.publish(arr);
  spinUntil(nullptr, 500);
  QTest::mouseClick(view, Qt::RightButton, Qt::NoModifier, c + QPoint(-10, 0));  // map (4.5, 3)
  ASSERT_TRUE(spinUntil([&] { return calls.size() >= 3; }, 5000)) << "no REMOVE: " << tool->lastResult().toStdString();
  EXPECT_EQ(calls[2].action, rescue_msgs::EditMap::Request::REMOVE);
  EXPECT_EQ(calls[2].annotation.id, 5u);
  // No store: the tool says so.
  srv.shutdown();
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, c + QPoint(-40, 20));
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, c + QPoint(20, -20));
  ASSERT_TRUE(spinUntil([&] { return tool->lastResult().contains("is not there"); }, 6000))
      << tool->lastResult().toStdString();
  tools->setCurrentTool(tools->getTool(0));
}

TEST_F(Gui, DraggingARobotsMapSendsItsNewAnchor) {
  rviz::ToolManager* tools = g_frame->getManager()->getToolManager();
  rviz::Tool* tool = nullptr;
  for (int i = 0; i < tools->numTools(); ++i)
    if (tools->getTool(i)->getClassId() == "rescue_gui/AlignMap") tool = tools->getTool(i);
  ASSERT_NE(tool, nullptr);
  tools->setCurrentTool(tool);
  auto graph = nh.advertise<rescue_msgs::RfidGraph>("/station/rfid_graph", 1, true);
  rescue_msgs::RfidGraph g;
  rescue_msgs::RfidNode start;
  start.uid = "start/zerg2", start.type = rescue_msgs::RfidNode::START, start.pose.x = 1.0, start.pose.y = 1.0;
  g.nodes.push_back(start);
  graph.publish(g);
  std::vector<rescue_msgs::MapAlignment> got;
  auto sub = nh.subscribe<rescue_msgs::MapAlignment>(
      "/station/map_alignment", 5, [&](const rescue_msgs::MapAlignmentConstPtr& m) { got.push_back(*m); });
  OperatorSelection::instance().setRobot("zerg2");
  spinUntil([&] { return sub.getNumPublishers() > 0; }, 3000);
  spinUntil(nullptr, 300);
  rviz::RenderPanel* view = g_frame->getManager()->getRenderPanel();
  const QPoint c(view->width() / 2, view->height() / 2);
  // Map (3, 2) to (6, 4): the entry at (1, 1) moves to (4, 3).
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, c + QPoint(-40, 20));
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, c + QPoint(20, -20));
  ASSERT_TRUE(spinUntil([&] { return !got.empty(); }, 5000)) << "no MapAlignment";
  EXPECT_EQ(got[0].robot, "zerg2");
  EXPECT_TRUE(got[0].manual);
  EXPECT_NEAR(got[0].map_from_robot.x, 4.0, 0.1);
  EXPECT_NEAR(got[0].map_from_robot.y, 3.0, 0.1);
  EXPECT_NEAR(got[0].map_from_robot.theta, 0.0, 1e-6);
  // A robot the station does not know: nothing is sent.
  OperatorSelection::instance().setRobot("zerg9");
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, c + QPoint(-40, 20));
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, c + QPoint(20, -20));
  spinUntil(nullptr, 300);
  EXPECT_EQ(got.size(), 1u);
  tools->setCurrentTool(tools->getTool(0));
}

int main(int argc, char** argv) {
  ros::init(argc, argv, "gui_interaction_test");
  QApplication app(argc, argv);
  testing::InitGoogleTest(&argc, argv);
  rviz::VisualizationFrame frame;
  frame.setSplashPath("");
  frame.initialize(QString::fromStdString(ros::package::getPath("rescue_gui") + "/test/gui_test.rviz"));
  frame.resize(1300, 800);
  frame.show();
  g_frame = &frame;
  spinUntil(nullptr, 1500);
  const int result = RUN_ALL_TESTS();
  g_frame = nullptr;
  return result;
}
