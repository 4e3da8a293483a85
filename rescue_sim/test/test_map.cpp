// Map loading, ray casting, wall counting, height field and path planning against hand-checked geometry.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "rescue_sim/map.h"
#include "rescue_sim/simulator.h"
#include "test_world.h"

using rescue_sim_test::room;

using rescue_sim::HeightField;
using rescue_sim::HeightPrimitive;
using rescue_sim::OccupancyMap;

namespace {

std::string tmpFile(const std::string& name, const std::string& content) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

}  // namespace

TEST(OccupancyMap, LoadsTheRealArenaMap) {
  const OccupancyMap m = OccupancyMap::loadYaml(std::string(RESCUE_SIM_DIR) + "/test/data/lse_arena.yaml");
  EXPECT_EQ(m.width(), 80);
  EXPECT_EQ(m.height(), 60);
  EXPECT_DOUBLE_EQ(m.resolution(), 0.05);
  // The outer wall is occupied, the middle of the lower room free (see the image).
  EXPECT_EQ(m.cell(0, 0), OccupancyMap::OCCUPIED);
  EXPECT_EQ(m.cell(40, 10), OccupancyMap::FREE);
  EXPECT_GT(m.freeArea(), 9.0);
  EXPECT_LT(m.freeArea(), 12.0);
}

TEST(OccupancyMap, ImageRowZeroIsTheTopAndNegateInverts) {
  // 3 x 2 binary PGM: black pixel at the top left.
  std::string pgm = "P5\n3 2\n255\n";
  pgm += std::string("\x00\xff\xff\xff\xff\xff", 6);
  const std::string img = tmpFile("tiny.pgm", pgm);
  const std::string yaml = tmpFile("tiny.yaml", "image: " + img +
                                                    "\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\nnegate: 0\n"
                                                    "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyMap m = OccupancyMap::loadYaml(yaml);
  EXPECT_EQ(m.cell(0, 1), OccupancyMap::OCCUPIED);  // top row is j = height - 1
  EXPECT_EQ(m.cell(0, 0), OccupancyMap::FREE);
  EXPECT_TRUE(m.solid(1.1, 2.9));
  EXPECT_FALSE(m.solid(1.1, 2.1));
  const std::string neg =
      tmpFile("tiny_neg.yaml", "image: " + img + "\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 1\n");
  EXPECT_EQ(OccupancyMap::loadYaml(neg).cell(0, 1), OccupancyMap::FREE);
}

TEST(OccupancyMap, BadFilesFailWithTheirName) {
  try {
    OccupancyMap::loadYaml("/nonexistent/map.yaml");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/map.yaml"), std::string::npos);
  }
  const std::string y = tmpFile("noimage.yaml", "resolution: 0.05\norigin: [0, 0, 0]\n");
  EXPECT_THROW(OccupancyMap::loadYaml(y), std::runtime_error);
}

TEST(Raycast, DistancesToTheWallsOfARoom) {
  const OccupancyMap m = room(10.0, 6.0);
  // The wall cells start at x = 9.95 and y = 5.95; the room's interior starts at 0.05.
  EXPECT_NEAR(m.raycast(5.0, 3.0, 0.0, 20.0), 4.95, 1e-9);
  EXPECT_NEAR(m.raycast(5.0, 3.0, M_PI, 20.0), 4.95, 1e-9);
  EXPECT_NEAR(m.raycast(5.0, 3.0, M_PI / 2, 20.0), 2.95, 1e-9);
  EXPECT_NEAR(m.raycast(5.0, 3.0, -M_PI / 4, 20.0), 2.95 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(m.raycast(5.0, 3.0, 0.0, 2.0), 2.0, 1e-12);  // nothing within range
  EXPECT_EQ(m.raycast(0.02, 3.0, 0.0, 5.0), 0.0);          // starts inside the wall
  // Any direction: the hit point lies on the wall boundary.
  for (double a = 0.05; a < 2 * M_PI; a += 0.37) {
    const double r = m.raycast(5.0, 3.0, a, 20.0);
    const double hx = 5.0 + r * std::cos(a), hy = 3.0 + r * std::sin(a);
    const bool on_wall = std::abs(hx - 9.95) < 1e-6 || std::abs(hx - 0.05) < 1e-6 || std::abs(hy - 5.95) < 1e-6 ||
                         std::abs(hy - 0.05) < 1e-6;
    EXPECT_TRUE(on_wall) << "angle " << a << " hit (" << hx << ", " << hy << ")";
  }
}

TEST(Raycast, WallsBetweenCountsDividingWalls) {
  OccupancyMap m = room(10.0, 6.0);
  for (int j = 0; j < m.height(); ++j) m.setCell(100, j, OccupancyMap::OCCUPIED);  // wall at x = 5.0..5.05
  EXPECT_EQ(m.wallsBetween(2.0, 3.0, 4.0, 3.0), 0);
  EXPECT_EQ(m.wallsBetween(2.0, 3.0, 8.0, 3.0), 1);
}

TEST(HeightField, RampStairsAndStepField) {
  HeightField h;
  HeightPrimitive ramp;
  ramp.x0 = 0;
  ramp.x1 = 2;
  ramp.y0 = 0;
  ramp.y1 = 1;
  ramp.rise = 0.4;
  h.add(ramp);
  EXPECT_NEAR(h.height(1.0, 0.5), 0.2, 1e-12);
  double gx, gy;
  h.gradient(1.0, 0.5, 0.1, &gx, &gy);
  EXPECT_NEAR(gx, 0.2, 1e-9);
  EXPECT_NEAR(gy, 0.0, 1e-12);
  EXPECT_EQ(h.height(3.0, 0.5), 0.0);

  HeightField s;
  HeightPrimitive st;
  st.type = HeightPrimitive::STAIRS;
  st.x0 = 0;
  st.x1 = 1;
  st.y0 = 0;
  st.y1 = 2;
  st.axis = 1;
  st.rise = 0.51;
  st.step_height = 0.17;
  s.add(st);
  // 3 steps -> 4 treads of 0.5 m: 0, 0.17, 0.34, 0.51.
  EXPECT_NEAR(s.height(0.5, 0.25), 0.0, 1e-12);
  EXPECT_NEAR(s.height(0.5, 0.75), 0.17, 1e-12);
  EXPECT_NEAR(s.height(0.5, 1.25), 0.34, 1e-12);
  EXPECT_NEAR(s.height(0.5, 1.75), 0.51, 1e-12);

  HeightField f;
  HeightPrimitive sf;
  sf.type = HeightPrimitive::STEP_FIELD;
  sf.x0 = 0;
  sf.x1 = 2;
  sf.y0 = 0;
  sf.y1 = 2;
  sf.block_size = 0.2;
  sf.max_height = 0.2;
  f.add(sf);
  int distinct[5] = {0, 0, 0, 0, 0};
  for (double x = 0.1; x < 2.0; x += 0.2)
    for (double y = 0.1; y < 2.0; y += 0.2) {
      const double v = f.height(x, y);
      const double level = v / 0.05;
      EXPECT_NEAR(level, std::round(level), 1e-9);  // quarter steps of max_height
      EXPECT_EQ(v, f.height(x + 0.05, y - 0.05));   // constant over a block
      distinct[static_cast<int>(std::round(level))]++;
    }
  for (int k = 0; k < 5; ++k) EXPECT_GT(distinct[k], 5) << "level " << k << " (100 blocks)";
}

TEST(PlanPath, GoesThroughTheDoorAndFailsWhenWalledIn) {
  OccupancyMap m = room(10.0, 6.0);
  for (int j = 0; j < m.height(); ++j)
    if (j < 50 || j > 70) m.setCell(100, j, OccupancyMap::OCCUPIED);  // door at y = 2.5..3.5
  const auto p = rescue_sim::planPath(m, 0.3, 2.0, 1.0, 8.0, 1.0);
  ASSERT_FALSE(p.empty());
  EXPECT_NEAR(p.back().first, 8.0, 1e-12);
  double max_y = 0.0, px = 2.0, py = 1.0;
  for (const auto& w : p) {
    // Every straight leg stays clear of walls.
    for (double f = 0; f <= 1.0; f += 0.01) EXPECT_FALSE(m.solid(px + f * (w.first - px), py + f * (w.second - py)));
    max_y = std::max(max_y, w.second);
    px = w.first;
    py = w.second;
  }
  EXPECT_GT(max_y, 2.5);  // it climbs to the door instead of going straight at y = 1
  for (int j = 0; j < m.height(); ++j) m.setCell(100, j, OccupancyMap::OCCUPIED);  // close the door
  EXPECT_TRUE(rescue_sim::planPath(m, 0.3, 2.0, 1.0, 8.0, 1.0).empty());
}

TEST(OccupancyMap, UnknownCellsAreSolidUnlessTheScenarioSaysOtherwise) {
  // The Willow Garage laser map: the interior of the block between the two long corridors (x 20..34 m, y 7..16 m)
  // was never seen, so it is unknown. From the upper corridor (y = 17.3) rays cast south must stop at its edge, well
  // before the lower corridor 11 m away; with the scenario's unknown_is_free they would pass (the bug of treating a
  // laser map's unknown as open space: lasers, cameras and radio through solid blocks).
  OccupancyMap m = OccupancyMap::loadYaml(std::string(RESCUE_SIM_DIR) + "/maps/willow.yaml");
  int rays = 0;
  for (double x = 21.0; x <= 33.0; x += 1.0) {
    ASSERT_FALSE(m.solid(x, 17.3)) << "the corridor at x = " << x;
    const double r = m.raycast(x, 17.3, -M_PI / 2, 11.0);
    EXPECT_LT(r, 2.0) << "a ray into the block at x = " << x << " went " << r << " m";
    const double ex = x, ey = 17.3 - r - 0.01;
    EXPECT_NE(m.cell(m.cellX(ex), m.cellY(ey)), OccupancyMap::FREE) << "the ray stopped in free space";
    ++rays;
  }
  EXPECT_EQ(rays, 13);
  EXPECT_GT(m.wallsBetween(27.0, 17.3, 27.0, 6.2), 0);  // radio: the block is a wall
  const double solid_area = m.freeArea();
  m.setUnknownIsFree(true);
  EXPECT_GT(m.raycast(27.0, 17.3, -M_PI / 2, 11.0), 5.0);  // nothing stops it inside the unknown now
  EXPECT_GT(m.freeArea(), 2.0 * solid_area);
  EXPECT_TRUE(m.solid(-1.0, 5.0)) << "outside the map stays solid";
}
