// The simulator's sensor mounts come from the robots' URDFs (rescue_description): parsed mounts against the files'
// numbers, a scan that moves with the URDF's laser, the side camera's view with its mount, and bad descriptions.
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "rescue_sim/robot_description.h"
#include "rescue_sim/simulator.h"
#include "test_world.h"

using namespace rescue_sim;

namespace {

std::string readUrdf(const std::string& robot) {
  std::ifstream in(std::string(RESCUE_DESCRIPTION_DIR) + "/urdf/" + robot + ".urdf");
  EXPECT_TRUE(in.good()) << robot;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The URDF with one joint's <origin .../> replaced.
std::string withOrigin(std::string xml, const std::string& joint, const std::string& origin) {
  const std::regex re("(<joint name=\"" + joint + "\"[\\s\\S]*?)<origin[^>]*/>");
  const std::string out = std::regex_replace(xml, re, "$1" + origin, std::regex_constants::format_first_only);
  EXPECT_NE(out, xml) << joint;
  return out;
}

struct Scans : SimSink {
  std::vector<LaserScanOut> scans;
  std::vector<ImageOut> images;
  void laser(const LaserScanOut& o) override { scans.push_back(o); }
  void image(const ImageOut& o) override { images.push_back(o); }
};

AgentSpec described(const std::string& robot, AgentSpec::Type type, const std::string& xml) {
  AgentSpec a = defaultsFor(type);
  a.name = robot + "1";
  applyDescription(xml, robot + ".urdf", &a);
  return a;
}

// The first noise-free scan of a Zerg described by `xml`, standing at (2, 2.5) facing +x in an 8 x 5 m room.
LaserScanOut firstScan(const std::string& xml) {
  Scenario s;
  s.name = "t";
  s.duration = 0.1;
  s.camera.enabled = false;
  AgentSpec a = described("zerg", AgentSpec::ZERG, xml);
  a.x = 2.0, a.y = 2.5, a.theta = 0.0;
  a.lasers[0].range_max = 30.0;
  a.lasers[0].dropout_probability = 0.0;
  a.lasers[0].range_sigma = 0.0;
  s.agents.push_back(a);
  Simulator sim(s, rescue_sim_test::room(8.0, 5.0));
  Scans out;
  while (!sim.finished()) sim.step(out);
  EXPECT_FALSE(out.scans.empty());
  return out.scans.empty() ? LaserScanOut() : out.scans.front();
}

}  // namespace

TEST(RobotDescription, MountsAreTheUrdfJointOrigins) {
  const std::map<std::string, Mount> z = mountsFromUrdf(readUrdf("zerg"));
  ASSERT_TRUE(z.count("laser"));
  EXPECT_DOUBLE_EQ(z.at("laser").x, 0.1);
  EXPECT_DOUBLE_EQ(z.at("laser").z, 0.3);
  EXPECT_NEAR(z.at("camera_color").x, 0.15, 1e-12);
  EXPECT_NEAR(z.at("camera_color").z, 0.5, 1e-12);
  EXPECT_NEAR(z.at("imu").z, 0.15, 1e-12);
  EXPECT_NEAR(z.at("base_link").x, 0.0, 0.0);
  const std::map<std::string, Mount> l = mountsFromUrdf(readUrdf("lurker"));
  // The side camera: rpy 0 0.6 pi/2 comes back as the same angles.
  EXPECT_NEAR(l.at("camera_side").yaw, M_PI / 2, 1e-9);
  EXPECT_NEAR(l.at("camera_side").pitch, 0.6, 1e-9);
  EXPECT_NEAR(l.at("camera_side").roll, 0.0, 1e-9);
  EXPECT_NEAR(l.at("camera_side").y, 0.15, 1e-12);
  // The tilting laser at servo angle 0: level at its joint's origin.
  EXPECT_NEAR(l.at("laser_tilt").x, 0.2, 1e-12);
  EXPECT_NEAR(l.at("laser_tilt").z, 0.45, 1e-12);
  EXPECT_NEAR(l.at("laser_tilt").pitch, 0.0, 1e-12);
}

TEST(RobotDescription, ChainedJointsCompose) {
  // base_link -> plate (x 1, yaw 90 deg) -> sensor (x 0.5 in the plate): the sensor at (1, 0.5), heading 90 deg.
  const std::string xml = R"(<robot name="r"><link name="base_link"/><link name="plate"/><link name="sensor"/>
    <joint name="a" type="fixed"><parent link="base_link"/><child link="plate"/><origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/></joint>
    <joint name="b" type="fixed"><parent link="plate"/><child link="sensor"/><origin xyz="0.5 0 0"/></joint></robot>)";
  const Mount m = mountsFromUrdf(xml).at("sensor");
  EXPECT_NEAR(m.x, 1.0, 1e-12);
  EXPECT_NEAR(m.y, 0.5, 1e-12);
  EXPECT_NEAR(m.yaw, M_PI / 2, 1e-12);
}

TEST(RobotDescription, AgentsTakeTheirUrdfMounts) {
  const AgentSpec l = described("lurker", AgentSpec::LURKER, readUrdf("lurker"));
  ASSERT_EQ(l.lasers.size(), 2u);
  EXPECT_NEAR(l.lasers[0].x, 0.1, 1e-12);
  EXPECT_NEAR(l.lasers[0].pitch, 0.0, 1e-12);
  EXPECT_NEAR(l.lasers[1].x, 0.2, 1e-12);
  EXPECT_NEAR(l.lasers[1].z, 0.45, 1e-12);
  EXPECT_NEAR(l.lasers[1].pitch, 35.0 * M_PI / 180.0, 1e-12);  // mount level + the scenario's tilt
  EXPECT_NEAR(l.camera_side.yaw, M_PI / 2, 1e-9);
  const AgentSpec r = described("responder", AgentSpec::PEDESTRIAN, readUrdf("responder"));
  EXPECT_NEAR(r.imu.z, 1.1, 1e-12);
  EXPECT_TRUE(r.lasers.empty());
}

TEST(RobotDescription, TheSimulatedScanMovesWithTheUrdfLaser) {
  // A Zerg facing the wall at x = 7.95 from x = 2: the middle beam measures the wall from the laser's mount. Moved
  // in the URDF (0.1 -> 0.6 m ahead, 0.2 m left), the scan moves with it.
  for (const double lx : {0.1, 0.6}) {
    const std::string xml =
        lx == 0.1 ? readUrdf("zerg") : withOrigin(readUrdf("zerg"), "laser_joint", "<origin xyz=\"0.6 0.2 0.3\"/>");
    const LaserScanOut sc = firstScan(xml);
    ASSERT_EQ(sc.ranges.size(), 683u);
    EXPECT_NEAR(sc.ranges[341], 7.95 - (2.0 + lx), 0.03) << lx;
    // The beam 90 deg to the left meets the wall at y = 4.95 from the laser's y.
    const int left =
        static_cast<int>(std::lround((0.5 * M_PI + 0.5 * sc.spec->fov) / (sc.spec->fov / (sc.spec->beams - 1))));
    EXPECT_NEAR(sc.ranges[left], 4.95 - (2.5 + (lx == 0.1 ? 0.0 : 0.2)), 0.03) << lx;
  }
}

TEST(RobotDescription, ATurnedLaserTurnsTheScan) {
  // Turned 90 deg left in the URDF, the laser's middle beam looks at the wall at y = 4.95.
  const LaserScanOut sc = firstScan(
      withOrigin(readUrdf("zerg"), "laser_joint", "<origin xyz=\"0 0 0.3\" rpy=\"0 0 1.5707963267948966\"/>"));
  ASSERT_EQ(sc.ranges.size(), 683u);
  EXPECT_NEAR(sc.ranges[341], 4.95 - 2.5, 0.03);
}

TEST(RobotDescription, TheSideCameraSeesFromItsMount) {
  // The Lurker's side camera, nominal and raised by 0.2 m: the image changes (the floor's texture is seen from
  // higher up), while two renders of the same mount are the same.
  auto render = [](const std::string& xml) {
    Scenario s;
    s.name = "t";
    s.duration = 0.2;
    s.camera.enabled = true;
    s.camera.blur = 0.0;
    s.camera.color_noise = s.camera.thermal_noise = 0.0;
    AgentSpec a = described("lurker", AgentSpec::LURKER, xml);
    a.x = 2.0, a.y = 1.0, a.theta = 0.0;
    s.agents.push_back(a);
    Simulator sim(s, rescue_sim_test::room(8.0, 5.0));
    return sim.renderSide(0).data;
  };
  const std::string nominal = readUrdf("lurker");
  const std::string raised =
      withOrigin(nominal, "camera_side_joint", "<origin xyz=\"0 0.15 0.5\" rpy=\"0 0.6 1.5707963267948966\"/>");
  EXPECT_EQ(render(nominal), render(nominal));
  EXPECT_NE(render(nominal), render(raised));
}

TEST(RobotDescription, BadDescriptionsNameWhatIsWrong) {
  auto message = [](const std::string& xml, AgentSpec::Type type) {
    AgentSpec a = defaultsFor(type);
    a.name = "zerg1";
    try {
      applyDescription(xml, "test.urdf", &a);
    } catch (const std::runtime_error& e) { return std::string(e.what()); }
    return std::string("no error");
  };
  const std::string zerg = readUrdf("zerg");
  // A frame a node needs is missing: named.
  std::string no_laser = std::regex_replace(zerg, std::regex("<link name=\"laser\">[\\s\\S]*?</link>"), "");
  no_laser = std::regex_replace(no_laser, std::regex("<joint name=\"laser_joint\"[\\s\\S]*?</joint>"), "");
  EXPECT_NE(message(no_laser, AgentSpec::ZERG).find("has no link 'laser'"), std::string::npos)
      << message(no_laser, AgentSpec::ZERG);
  EXPECT_NE(message("<robot name='x'><link name='base_link'/></robot>", AgentSpec::ZERG).find("has no link 'laser'"),
            std::string::npos);
  EXPECT_NE(message("not xml at all", AgentSpec::ZERG).find("not a valid URDF"), std::string::npos);
  EXPECT_NE(message("<robot name='x'><link name='chassis'/></robot>", AgentSpec::ZERG).find("not base_link"),
            std::string::npos);
  // A rolled laser cannot be simulated: refused, not ignored.
  EXPECT_NE(message(withOrigin(zerg, "laser_joint", "<origin xyz=\"0.1 0 0.3\" rpy=\"0.2 0 0\"/>"), AgentSpec::ZERG)
                .find("'laser' is mounted rolled"),
            std::string::npos);
  EXPECT_EQ(message(zerg, AgentSpec::ZERG), "no error");
}
