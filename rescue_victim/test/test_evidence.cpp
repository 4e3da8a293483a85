#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "rescue_victim/evidence.h"

using namespace rescue_victim;

TEST(Blobs, SameAsOpenCvConnectedComponents) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    cv::Mat noise(60, 80, CV_8U), mask;
    cv::randu(noise, 0, 255);
    cv::GaussianBlur(noise, noise, cv::Size(5, 5), 0);
    cv::threshold(noise, mask, 127 + trial % 5, 255, cv::THRESH_BINARY);
    std::vector<Blob> ours = runLengthBlobs(mask, 1);
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
    ASSERT_EQ(static_cast<int>(ours.size()), n - 1) << trial;
    std::multiset<std::array<int, 5>> a, b;
    for (const Blob& o : ours) a.insert({o.box.x, o.box.y, o.box.width, o.box.height, o.pixels});
    for (int k = 1; k < n; ++k)
      b.insert({stats.at<int>(k, cv::CC_STAT_LEFT), stats.at<int>(k, cv::CC_STAT_TOP),
                stats.at<int>(k, cv::CC_STAT_WIDTH), stats.at<int>(k, cv::CC_STAT_HEIGHT),
                stats.at<int>(k, cv::CC_STAT_AREA)});
    EXPECT_EQ(a, b) << trial;
  }
}

TEST(Blobs, MinimumSizeAndDiagonalTouch) {
  cv::Mat m = cv::Mat::zeros(10, 10, CV_8U);
  m.at<uint8_t>(1, 1) = m.at<uint8_t>(2, 2) = m.at<uint8_t>(3, 3) = 255;  // one diagonal blob of 3
  m(cv::Rect(6, 6, 3, 2)).setTo(255);                                     // a blob of 6
  std::vector<Blob> all = runLengthBlobs(m, 1), big = runLengthBlobs(m, 4);
  ASSERT_EQ(all.size(), 2u);
  ASSERT_EQ(big.size(), 1u);
  EXPECT_EQ(big[0].pixels, 6);
  EXPECT_EQ(big[0].box, cv::Rect(6, 6, 3, 2));
}

TEST(Colour, SkinClassSeparatesSkinFromGreyAndBlue) {
  cv::Mat img(20, 60, CV_8UC3, cv::Scalar(90, 90, 90));
  img(cv::Rect(0, 0, 20, 20)).setTo(cv::Scalar(120, 165, 225));  // BGR skin
  img(cv::Rect(40, 0, 20, 20)).setTo(cv::Scalar(200, 80, 40));   // blue
  const cv::Mat mask = classifyYuv(img, ExtractorOptions().skin);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(0, 0, 20, 20))), 400);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(20, 0, 40, 20))), 0);
}

TEST(Motion, RunningAverageAndEgoMotionGating) {
  MotionOptions o;
  o.settle_frames = 2;
  MotionDetector d(o);
  cv::Mat still(40, 40, CV_8U, cv::Scalar(50));
  for (int k = 0; k < 5; ++k) EXPECT_EQ(cv::countNonZero(d.update(still, false)), 0);
  cv::Mat moved = still.clone();
  moved(cv::Rect(10, 10, 8, 8)).setTo(200);  // |AVG - I| = (1 - beta) 150 > 25
  cv::Mat m = d.update(moved, false);
  EXPECT_EQ(cv::countNonZero(m), 64);
  EXPECT_EQ(cv::countNonZero(m(cv::Rect(10, 10, 8, 8))), 64);
  // The robot drives: the background is void, nothing is reported until it settled again.
  EXPECT_EQ(cv::countNonZero(d.update(moved, true)), 0);
  EXPECT_FALSE(d.ready());
  for (int k = 0; k < 3; ++k) EXPECT_EQ(cv::countNonZero(d.update(moved, false)), 0);
  EXPECT_TRUE(d.ready());
}

TEST(Faces, RealFaceFoundUprightAndRotatedCoffeeNot) {
  FaceOptions o;
  o.cascade = FACE_CASCADE;
  FaceDetector d;
  std::string error;
  ASSERT_TRUE(d.load(o, &error)) << error;
  cv::Mat face = cv::imread("data/astronaut_128.png", cv::IMREAD_GRAYSCALE);
  cv::Mat coffee = cv::imread("data/coffee_150.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(face.empty());
  ASSERT_FALSE(coffee.empty());
  const std::vector<cv::Rect> up = d.detect(face);
  ASSERT_EQ(up.size(), 1u);
  EXPECT_NEAR(up[0].x + up[0].width / 2, 56, 12);  // the face in the crop: centre (56, 47), 51 px wide
  EXPECT_NEAR(up[0].y + up[0].height / 2, 47, 12);
  EXPECT_TRUE(d.detect(coffee).empty());
  // Lying: rotated by 90 deg. Only the rotated search finds it, and maps it back into the rotated image.
  cv::Mat lying;
  cv::rotate(face, lying, cv::ROTATE_90_COUNTERCLOCKWISE);
  const std::vector<cv::Rect> rot = d.detect(lying);
  ASSERT_EQ(rot.size(), 1u);
  // (x, y) in the upright image lands at (y, W - 1 - x) after a counter-clockwise turn.
  EXPECT_NEAR(rot[0].x + rot[0].width / 2, 47, 12);
  EXPECT_NEAR(rot[0].y + rot[0].height / 2, 127 - 56, 12);
  FaceOptions upright = o;
  upright.rotations = {0};
  FaceDetector d0;
  ASSERT_TRUE(d0.load(upright, &error));
  EXPECT_TRUE(d0.detect(lying).empty());
}

TEST(Faces, MissingCascadeIsAClearError) {
  FaceOptions o;
  o.cascade = "/nonexistent/cascade.xml";
  FaceDetector d;
  std::string error;
  EXPECT_FALSE(d.load(o, &error));
  EXPECT_NE(error.find("/nonexistent/cascade.xml"), std::string::npos);
  EXPECT_TRUE(d.detect(cv::Mat::zeros(50, 50, CV_8U)).empty());
}

TEST(Registration, PixelRayMeetsTheScan) {
  const PinholeCamera cam = PinholeCamera::fromFov(320, 240, M_PI / 2);  // f = 160
  // A wall 2 m ahead: scan points (x right, z forward) across the view.
  std::vector<Eigen::Vector3d> scan;
  for (double x = -3; x <= 3; x += 0.01) scan.emplace_back(x, 0.2, 2.0);
  const Eigen::Vector3d c = registerPixel(cam, 160 + 80, 120 - 40, scan);  // ray (0.5, -0.25, 1)
  ASSERT_TRUE(c.allFinite());
  EXPECT_NEAR(c.z(), 2.0, 0.02);
  EXPECT_NEAR(c.x(), 1.0, 0.02);
  EXPECT_NEAR(c.y(), -0.5, 0.02);
  EXPECT_FALSE(registerPixel(cam, 160, 120, {}).allFinite());  // no scan: not placed
  std::vector<Eigen::Vector3d> bad{Eigen::Vector3d(NAN, 0, 1)};
  EXPECT_FALSE(registerPixel(cam, 160, 120, bad).allFinite());
}

TEST(Registration, ABoxTakesTheNearestSurfaceInItsSpan) {
  const PinholeCamera cam = PinholeCamera::fromFov(320, 240, M_PI / 2);  // f = 160
  // A wall 4 m ahead, a body 2 m ahead covering x in [-0.3, 0.1] m (bearings -8.5 .. 2.9 deg).
  std::vector<Eigen::Vector3d> scan;
  for (double b = -0.7; b <= 0.7; b += 0.005) {
    const double body = b > std::atan2(-0.3, 2.0) && b < std::atan2(0.1, 2.0);
    const double r = body ? 2.0 / std::cos(b) : 4.0 / std::cos(b);
    scan.emplace_back(r * std::sin(b), 0.0, r * std::cos(b));
  }
  // An arm's box from u = 150 to 180 (bearings -3.6 .. 7.1 deg): its centre ray (u = 165, 1.8 deg) meets the body,
  // and its right part the wall; a box right of the body (u 175..195) sees only the wall.
  const Eigen::Vector3d arm = registerBox(cam, cv::Rect(150, 100, 30, 20), scan);
  EXPECT_NEAR(arm.z(), 2.0, 0.05);
  const Eigen::Vector3d wall = registerBox(cam, cv::Rect(175, 100, 20, 20), scan);
  EXPECT_NEAR(wall.z(), 4.0, 0.05);
  // A box whose centre ray misses the body but whose span covers it: the body, not the wall behind.
  const Eigen::Vector3d edge = registerBox(cam, cv::Rect(160, 100, 40, 20), scan);  // centre u = 180, on the wall
  EXPECT_NEAR(registerPixel(cam, 180, 110, scan).z(), 4.0, 0.05);
  EXPECT_NEAR(edge.z(), 2.0, 0.05);
  EXPECT_FALSE(registerBox(cam, cv::Rect(150, 100, 30, 20), {}).allFinite());
}

TEST(Extractor, UniformThermalAndWrongEncodingAreReportedAndSkipped) {
  ExtractorOptions o;
  o.face.cascade = FACE_CASCADE;
  EvidenceExtractor x(o);
  std::string warning;
  ASSERT_TRUE(x.loadFaces(&warning));
  cv::Mat bgr(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  bgr(cv::Rect(100, 100, 30, 40)).setTo(cv::Scalar(120, 165, 225));
  cv::Mat flat(120, 160, CV_8U, cv::Scalar(200));  // hot everywhere: no signal, not one huge heat blob
  std::vector<Evidence> f = x.extract(bgr, flat, false, &warning);
  EXPECT_NE(warning.find("uniform"), std::string::npos);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].type, COLOR_SKIN);
  EXPECT_EQ(f[0].box, cv::Rect(100, 100, 30, 40));
  f = x.extract(cv::Mat(240, 320, CV_8UC1, cv::Scalar(0)), cv::Mat(), false, &warning);
  EXPECT_TRUE(f.empty());
  EXPECT_NE(warning.find("BGR"), std::string::npos);
}

TEST(Extractor, HeatBlobPlacedAndMappedIntoTheColourImage) {
  ExtractorOptions o;
  o.face.cascade = FACE_CASCADE;
  EvidenceExtractor x(o);
  cv::Mat bgr(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::Mat ir(120, 160, CV_8U, cv::Scalar(60));
  ir(cv::Rect(70, 50, 20, 20)).setTo(180);
  std::vector<Evidence> f = x.extract(bgr, ir, false);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].type, IR_HEAT);
  const PinholeCamera color = PinholeCamera::fromFov(320, 240, 1.047),
                      thermal = PinholeCamera::fromFov(160, 120, 1.047);
  std::vector<Eigen::Vector3d> scan;
  for (double xx = -3; xx <= 3; xx += 0.01) scan.emplace_back(xx, 0.0, 3.0);
  x.place(&f, color, thermal, scan);
  // Same field of view at twice the resolution: the box doubles.
  EXPECT_NEAR(f[0].box_color.x, 140, 1);
  EXPECT_NEAR(f[0].box_color.width, 40, 2);
  EXPECT_NEAR(f[0].range, 3.0, 0.05);
}
