// Visual odometry parts: the tile-coding classifier (learning, save/load, bad files), the rotation filter of
// Algorithm 1 on trackings with a known rotation, and the full tracker on a synthetic texture sliding sideways.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "rescue_slam/visual_odometry.h"

using rescue_slam::Motion;
using rescue_slam::TileCodingClassifier;
using rescue_slam::Tracking;

namespace {
// Over 1 to 4 frames, forward: features slide left by 4 px per frame; backward: right; none: jitter under a pixel.
Tracking sample(Motion m, std::mt19937& rng) {
  std::uniform_real_distribution<float> x(20, 300), y(20, 220), j(-0.4f, 0.4f);
  std::uniform_int_distribution<int> frames(1, 4);
  Tracking t;
  t.frames = frames(rng);
  t.start = cv::Point2f(x(rng), y(rng));
  const float dx = (m == Motion::FORWARD ? -4.0f : m == Motion::BACKWARD ? 4.0f : 0.0f) * t.frames;
  t.end = t.start + cv::Point2f(dx + j(rng), j(rng));
  return t;
}
}  // namespace

TEST(TileCoding, LearnsDirectionAndLengthAndRoundTrips) {
  std::mt19937 rng(3);
  TileCodingClassifier c;
  for (int i = 0; i < 3000; ++i)
    for (Motion m : {Motion::NONE, Motion::FORWARD, Motion::BACKWARD}) c.train(sample(m, rng), m);
  int ok = 0, n = 0;
  for (int i = 0; i < 300; ++i)
    for (Motion m : {Motion::NONE, Motion::FORWARD, Motion::BACKWARD}) ok += c.classify(sample(m, rng)) == m, ++n;
  EXPECT_GT(double(ok) / n, 0.95);  // measured 0.966; untrained (uniform) it is 1/3
  // Probabilities over the active tiles sum to one after training.
  const auto p = c.probabilities(sample(Motion::FORWARD, rng));
  EXPECT_NEAR(p[0] + p[1] + p[2], 1.0, 0.05);
  const std::string path = "/tmp/test_tile_coding.model";
  c.save(path);
  const TileCodingClassifier d = TileCodingClassifier::load(path);
  for (int i = 0; i < 50; ++i) {
    const Tracking t = sample(static_cast<Motion>(i % 3), rng);
    EXPECT_EQ(c.classify(t), d.classify(t));
  }
  std::ofstream(path) << "rescue_slam_tile_coding 2\n320 240 8 6 60 7 10 5\n0 0.1 0.1\n";  // truncated
  EXPECT_THROW(TileCodingClassifier::load(path), std::runtime_error);
  std::ofstream(path) << "something else\n";
  EXPECT_THROW(TileCodingClassifier::load(path), std::runtime_error);
  std::remove(path.c_str());
}

TEST(RotationFilter, FindsCentreAndAngleOfAKnownRotation) {
  // 80 features rotated by 3 degrees about (150, 130): the centre and angle must come back.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> x(10, 310), y(10, 230);
  const cv::Point2f c(150, 130);
  const double a = 3.0 * M_PI / 180.0;
  std::vector<Tracking> t;
  for (int i = 0; i < 80; ++i) {
    Tracking k;
    k.start = cv::Point2f(x(rng), y(rng));
    const cv::Point2f v = k.start - c;
    k.end = c + cv::Point2f(float(std::cos(a) * v.x - std::sin(a) * v.y), float(std::sin(a) * v.x + std::cos(a) * v.y));
    k.frames = 1;
    t.push_back(k);
  }
  rescue_slam::RotationFilterOptions o;
  const auto r = rescue_slam::estimateRotation(t, cv::Size(320, 240), o, &rng);
  ASSERT_TRUE(r.valid);
  EXPECT_LT(cv::norm(r.centre - c), o.bin_size);
  EXPECT_NEAR(r.angle, a, 0.2 * M_PI / 180.0);
  rescue_slam::derotate(r, &t);
  double residual = 0.0;
  for (const auto& k : t) residual = std::max(residual, cv::norm(k.end - k.start));
  EXPECT_LT(residual, 1.0);  // px: the rotation is gone
}

TEST(RotationFilter, PureTranslationIsNotARotation) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> x(10, 310), y(10, 230), j(-0.3f, 0.3f);
  std::vector<Tracking> t;
  for (int i = 0; i < 80; ++i) {
    Tracking k;
    k.start = cv::Point2f(x(rng), y(rng));
    k.end = k.start + cv::Point2f(-6.0f + j(rng), j(rng));
    k.frames = 2;
    t.push_back(k);
  }
  const auto r = rescue_slam::estimateRotation(t, cv::Size(320, 240), rescue_slam::RotationFilterOptions(), &rng);
  EXPECT_FALSE(r.valid);  // parallel flow: the bisectors meet far outside the image, if at all
}

TEST(VisualOdometry, SlidingTextureIsForwardAndDistanceFollowsTheSpeed) {
  // Train on synthetic trackings, then feed a random texture that slides 4 px left per frame (forward, as the side
  // camera sees it) for 20 frames at 10 Hz, speed 0.25 m/s: 19 moving frames -> 0.475 m.
  std::mt19937 rng(9);
  TileCodingClassifier c;
  for (int i = 0; i < 3000; ++i)
    for (Motion m : {Motion::NONE, Motion::FORWARD, Motion::BACKWARD}) c.train(sample(m, rng), m);
  cv::Mat big(240, 800, CV_8U);
  cv::randu(big, 0, 255);
  cv::GaussianBlur(big, big, cv::Size(7, 7), 2.0);
  rescue_slam::VisualOdometry vo(c);
  int forward = 0;
  rescue_slam::VisualOdometryFrame r;
  for (int k = 0; k < 20; ++k) {
    const cv::Mat frame = big(cv::Rect(4 * k, 0, 320, 240)).clone();
    r = vo.update(frame, 0.1 * k, 0.25, 0.0);
    forward += r.motion == Motion::FORWARD;
  }
  EXPECT_GE(forward, 17);
  EXPECT_NEAR(r.pose.x, 0.25 * 0.1 * forward, 1e-9);
  EXPECT_NEAR(r.pose.y, 0.0, 1e-9);
  // A still image afterwards: no motion once the trackings have restarted (max_track_frames).
  const cv::Mat still = big(cv::Rect(76, 0, 320, 240)).clone();
  for (int k = 0; k < 6; ++k) r = vo.update(still, 2.0 + 0.1 * k, 0.25, 0.0);
  EXPECT_EQ(r.motion, Motion::NONE);
}
