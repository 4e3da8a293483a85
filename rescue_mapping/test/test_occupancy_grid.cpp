// Occupancy grid: log-odds values of the inverse sensor model by hand, max-range readings, bad readings, rolling
// without losing cells, the inflated planning copy, and map_server output.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "rescue_mapping/occupancy_grid.h"

using namespace rescue_mapping;

namespace {
OccupancyGridOptions small() {
  OccupancyGridOptions o;
  o.resolution = 0.1;
  o.width = o.height = 20;
  return o;
}
}  // namespace

TEST(OccupancyGrid, OneBeamFreeBeforeOccupiedAtTheEnd) {
  OccupancyGrid g(small());
  // From (0.05, 1.05) along +x to (1.05, 1.05): cells 0..9 of row 10 free, cell 10 occupied.
  g.insertRay(0.05, 1.05, 1.05, 1.05, true);
  const double l_free = std::log(0.2 / 0.8), l_occ = std::log(0.8 / 0.2);
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(g.logOdds(i, 10), l_free, 1e-6) << i;
  EXPECT_NEAR(g.logOdds(10, 10), l_occ, 1e-6);
  EXPECT_NEAR(g.probability(10, 10), 0.8, 1e-6);
  EXPECT_FALSE(g.explored(11, 10));
  EXPECT_FALSE(g.explored(5, 11));
  EXPECT_EQ(g.occupancyValue(11, 10), -1);
  EXPECT_EQ(g.occupancyValue(10, 10), 80);
  // Bayes in log-odds: a second hit adds the same amount; 0.8 twice gives 16/17.
  g.insertRay(0.05, 1.05, 1.05, 1.05, true);
  EXPECT_NEAR(g.probability(10, 10), 16.0 / 17.0, 1e-6);
}

TEST(OccupancyGrid, ClampsLogOdds) {
  OccupancyGrid g(small());
  for (int k = 0; k < 50; ++k) g.insertRay(0.05, 0.05, 0.55, 0.05, true);
  EXPECT_NEAR(g.logOdds(5, 0), 5.0, 1e-6);
  EXPECT_NEAR(g.logOdds(0, 0), -5.0, 1e-6);
}

TEST(OccupancyGrid, ScanMaxRangeClearsAndBadReadingsAreSkipped) {
  OccupancyGrid g(small());
  const std::vector<float> ranges = {0.5f, std::numeric_limits<float>::quiet_NaN(), -1.0f,
                                     4.0f, std::numeric_limits<float>::infinity(),  0.001f};
  // Beams at 0, 60, 120, 180, 240, 300 degrees from a sensor in the middle.
  const auto s = g.insertScan(Eigen::Vector3d(1.05, 1.05, 0.0), ranges, 0.0, M_PI / 3, 0.02, 0.8);
  EXPECT_EQ(s.beams, 6);
  EXPECT_EQ(s.hits, 1);
  EXPECT_EQ(s.max_range, 2);              // 4.0 (at range_max) and +inf (no return)
  EXPECT_EQ(s.rejected, 3);               // NaN, negative, below range_min
  EXPECT_GT(g.probability(15, 10), 0.7);  // the hit at 0.5 m east
  // The max-range beam at 180 degrees (west) clears 0.8 m, to cell 2, and marks no end.
  for (int i = 2; i < 10; ++i) EXPECT_NEAR(g.probability(i, 10), 0.2, 1e-6) << i;
  EXPECT_FALSE(g.explored(1, 10));
  // A pose with NaN inserts nothing.
  OccupancyGrid h(small());
  EXPECT_EQ(h.insertScan(Eigen::Vector3d(NAN, 0, 0), ranges, 0.0, 0.1, 0.02, 0.8).rejected, 6);
}

TEST(OccupancyGrid, RecenterKeepsCellsThatStayInside) {
  OccupancyGrid g(small());
  g.insertRay(0.55, 0.55, 1.55, 0.55, true);  // row 5, end at cell (15, 5)
  const float end = g.logOdds(15, 5), free = g.logOdds(12, 5);
  // Move the centre 0.3 m east and 0.2 m north: by 3 and 2 whole cells... of the centre cell (10, 10) -> (13, 12).
  g.recenter(1.35, 1.25);
  EXPECT_NEAR(g.origin().x(), 0.3, 1e-9);
  EXPECT_NEAR(g.origin().y(), 0.2, 1e-9);
  EXPECT_FLOAT_EQ(g.logOdds(12, 3), end);
  EXPECT_FLOAT_EQ(g.logOdds(9, 3), free);
  int i, j;
  ASSERT_TRUE(g.cellOf(1.55, 0.55, &i, &j));
  EXPECT_EQ(i, 12);
  EXPECT_EQ(j, 3);
  // Cells that entered are unexplored; those that left are gone.
  EXPECT_FALSE(g.explored(19, 19));
  g.recenter(-5.0, -5.0);
  for (int jj = 0; jj < g.height(); ++jj)
    for (int ii = 0; ii < g.width(); ++ii) EXPECT_FALSE(g.explored(ii, jj));
}

TEST(OccupancyGrid, InflationKeepsWallsAndSpreadsAGaussian) {
  OccupancyGrid g(small());
  for (int k = 0; k < 3; ++k) g.insertRay(0.05, 1.05, 1.05, 1.05, true);
  const auto p = inflatedProbabilities(g, 0.2, 3.0, 0.5f);
  const double wall = g.probability(10, 10);
  EXPECT_NEAR(p[10 * 20 + 10], wall, 1e-6);
  // Two cells (0.2 m = 1 sigma) to the north of the wall: exp(-1/2) of it, or 0.5 from the unknown cells nearby.
  EXPECT_NEAR(p[12 * 20 + 10], std::max(wall * std::exp(-0.5), 0.5), 1e-5);
  // Free cells next to the wall are costlier than far free cells.
  EXPECT_GT(p[10 * 20 + 9], p[10 * 20 + 2]);
}

TEST(OccupancyGrid, PlanningValuesKeepUnknownApart) {
  OccupancyGrid g(small());
  for (int k = 0; k < 3; ++k) g.insertRay(0.05, 1.05, 1.05, 1.05, true);  // row j = 10: free, then a wall at i = 10
  const auto v = planningValues(g, 0.2);
  const auto p = inflatedProbabilities(g, 0.2, 3.0, 0.5f);
  EXPECT_EQ(v[10 * 20 + 2], static_cast<int8_t>(std::lround(100 * p[10 * 20 + 2])));  // observed free: its cost
  EXPECT_LT(v[10 * 20 + 2], 50);   // free, though unknown cells beside it spread some cost into it
  EXPECT_GE(v[10 * 20 + 10], 65);  // the wall
  EXPECT_EQ(v[0], -1);             // far from everything, never observed
  EXPECT_GT(v[11 * 20 + 10], 50);  // never observed but beside the wall: costlier than unknown
  EXPECT_EQ(v[15 * 20 + 2], -1);   // never observed, nothing near
}

TEST(OccupancyGrid, WritesMapServerFiles) {
  OccupancyGrid g(small(), Eigen::Vector2d(-1.0, 2.0));
  g.insertRay(-0.95, 2.05, 0.05, 2.05, true);
  const std::string pgm = ::testing::TempDir() + "grid.pgm", yaml = ::testing::TempDir() + "grid.yaml";
  std::string err;
  ASSERT_TRUE(g.writeMapServer(pgm, yaml, &err)) << err;
  std::ifstream in(pgm, std::ios::binary);
  std::string magic, comment;
  int w, h, maxv;
  in >> magic;
  in.ignore();
  std::getline(in, comment);
  in >> w >> h >> maxv;
  in.ignore();
  EXPECT_EQ(magic, "P5");
  EXPECT_EQ(w, 20);
  EXPECT_EQ(h, 20);
  std::vector<unsigned char> px(400);
  in.read(reinterpret_cast<char*>(px.data()), 400);
  // Row 0 of the grid is the image's last row: free cells 254, the hit 0, the rest unknown 205.
  EXPECT_EQ(px[19 * 20 + 0], 254);
  EXPECT_EQ(px[19 * 20 + 10], 0);
  EXPECT_EQ(px[0], 205);
  std::ifstream y(yaml);
  std::stringstream ss;
  ss << y.rdbuf();
  EXPECT_NE(ss.str().find("origin: [-1, 2, 0.0]"), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("image: grid.pgm"), std::string::npos);
}
