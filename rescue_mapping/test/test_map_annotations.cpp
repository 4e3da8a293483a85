#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "rescue_mapping/map_annotations.h"

using namespace rescue_mapping;

namespace {
Annotation square(int type, double x0, double y0, double x1, double y1) {
  Annotation a;
  a.type = type;
  a.polygon = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return a;
}
}  // namespace

TEST(MapAnnotations, ValidityAndInside) {
  std::string why;
  EXPECT_TRUE(validAnnotation(square(ANNOTATION_HAZARD, 0, 0, 1, 2), &why));
  EXPECT_NEAR(polygonArea(square(0, 0, 0, 1, 2).polygon), 2.0, 1e-12);
  Annotation a = square(7, 0, 0, 1, 1);
  EXPECT_FALSE(validAnnotation(a, &why));
  EXPECT_NE(why.find("unknown annotation type 7"), std::string::npos);
  a = square(0, 0, 0, 1, 1);
  a.polygon.resize(2);
  EXPECT_FALSE(validAnnotation(a, &why));
  a = square(0, 0, 0, 1, 1);
  a.polygon[2].x() = NAN;
  EXPECT_FALSE(validAnnotation(a, &why));
  EXPECT_FALSE(validAnnotation(square(0, 0, 0, 1, 0), &why));  // a line, no area
  // An L shape: the notch is outside.
  const std::vector<Eigen::Vector2d> l = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_TRUE(insidePolygon({0.5, 1.5}, l));
  EXPECT_TRUE(insidePolygon({1.5, 0.5}, l));
  EXPECT_FALSE(insidePolygon({1.5, 1.5}, l));
  EXPECT_FALSE(insidePolygon({3.0, 0.5}, l));
}

TEST(MapAnnotations, StoreAssignsIdsAndSurvivesARestart) {
  const std::string path = ::testing::TempDir() + "annotations_test.yaml";
  std::remove(path.c_str());
  AnnotationStore s;
  std::string why;
  ASSERT_TRUE(s.load(path, &why)) << why;  // no file yet: empty
  Annotation a = square(ANNOTATION_BLOCKED, 1, 1, 2, 3);
  a.label = "stairwell collapsed";
  a.author = "operator";
  a.created = 1767225620.5;
  EXPECT_EQ(s.add(a, &why), 1u);
  EXPECT_EQ(s.add(square(ANNOTATION_HAZARD, 5, 5, 6, 6), &why), 2u);
  EXPECT_EQ(s.add(square(9, 0, 0, 1, 1), &why), 0u);
  EXPECT_TRUE(s.remove(2, &why));
  EXPECT_FALSE(s.remove(2, &why));
  EXPECT_NE(why.find("no annotation with id 2"), std::string::npos);
  ASSERT_TRUE(s.save(path, &why)) << why;
  AnnotationStore t;
  ASSERT_TRUE(t.load(path, &why)) << why;
  ASSERT_EQ(t.annotations().size(), 1u);
  EXPECT_EQ(t.annotations()[0].label, "stairwell collapsed");
  EXPECT_EQ(t.annotations()[0].type, ANNOTATION_BLOCKED);
  EXPECT_NEAR(t.annotations()[0].polygon[2].y(), 3.0, 1e-12);
  EXPECT_NEAR(t.annotations()[0].created, 1767225620.5, 1e-3);
  EXPECT_EQ(t.add(square(ANNOTATION_FREE, 0, 0, 1, 1), &why), 3u);  // ids never reused
  // A malformed file: refused with the file and the reason, the store unchanged.
  std::ofstream(path) << "annotations:\n  - {id: 4, type: lava, polygon: [[0, 0], [1, 0], [1, 1]]}\n";
  EXPECT_FALSE(t.load(path, &why));
  EXPECT_NE(why.find(path), std::string::npos);
  EXPECT_NE(why.find("unknown annotation type"), std::string::npos);
  EXPECT_EQ(t.annotations().size(), 2u);
}

TEST(MapAnnotations, BurntIntoAGridInTheOdomFrame) {
  // A 10 x 10 grid of 0.1 m cells, corner at (0, 0) in odom; odom is the map turned by 90 deg and moved by (5, 0):
  // map = R(90) * odom + (5, 0). The map square [4, 4.5] x [0.2, 0.5] is odom x in [0.2, 0.5], y in [0.5, 1.0].
  std::vector<int8_t> v(100, 10);
  const Eigen::Isometry2d map_from_odom = Eigen::Translation2d(5.0, 0.0) * Eigen::Rotation2Dd(M_PI / 2);
  const std::vector<Annotation> as = {square(ANNOTATION_BLOCKED, 4.0, 0.2, 4.5, 0.5),
                                      square(ANNOTATION_FREE, 4.0, 0.0, 4.5, 0.35),
                                      square(ANNOTATION_HAZARD, 3.0, 0.6, 3.2, 0.8)};
  const int changed = applyAnnotations(&v, 10, 10, 0.1, Eigen::Vector2d::Zero(), map_from_odom, as);
  // Blocked: cells x 2..4 (centres 0.25, 0.35, 0.45), y 5..9 (0.55 .. 0.95): 15 cells; blocked wins over free.
  int blocked = 0;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) blocked += v[y * 10 + x] == 100;
  EXPECT_EQ(blocked, 15);
  EXPECT_EQ(v[5 * 10 + 2], 100);
  EXPECT_EQ(v[4 * 10 + 2], 10);  // y centre 0.45: map x = 4.55, outside
  // Free where not blocked: map x in [4, 4.5], y in [0, 0.2) -> odom x 0.05 .. 0.15 (cells 0, 1), y 5..9.
  EXPECT_EQ(v[5 * 10 + 0], 0);
  EXPECT_EQ(v[9 * 10 + 1], 0);
  // Hazard: map [3, 3.2] x [0.6, 0.8] -> odom x 0.65 .. 0.75 (cells 6, 7), y 1.85 .. 2.0: outside this grid.
  // Changes counted per pass: free sets x 0..2 (15 cells), then blocked sets x 2..4 (15, of which 5 were freed).
  EXPECT_EQ(changed, 30);
  int touched = 0;
  for (int8_t c : v) touched += c != 10;
  EXPECT_EQ(touched, 25);
  std::vector<int8_t> w(100, 90);
  applyAnnotations(&w, 10, 10, 0.1, Eigen::Vector2d::Zero(), Eigen::Isometry2d::Identity(),
                   {square(ANNOTATION_HAZARD, 0.0, 0.0, 0.3, 0.3)});
  EXPECT_EQ(w[0], 90);  // a hazard never lowers a cost
  std::vector<int8_t> u(100, 0);
  applyAnnotations(&u, 10, 10, 0.1, Eigen::Vector2d::Zero(), Eigen::Isometry2d::Identity(),
                   {square(ANNOTATION_HAZARD, 0.0, 0.0, 0.3, 0.3)});
  EXPECT_EQ(u[0], 70);
  EXPECT_EQ(u[3], 0);
  EXPECT_EQ(applyAnnotations(&u, 11, 10, 0.1, Eigen::Vector2d::Zero(), Eigen::Isometry2d::Identity(), as), 0);
}
