// ThermalEye frames: where they come from (source strings), grabbed frames of every pixel format brought to the
// sensor's 160x120 mono8 with values checked by hand, "no signal" and empty frames refused, an image sequence and a
// video file read back in order, and the nominal intrinsics from the field of view.
#include <cmath>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rescue_drivers/thermal_camera.h"

using namespace rescue_drivers::thermal;

namespace {
// A PAL-sized grab with a bright square whose column encodes the frame number.
cv::Mat numbered(int k, int w = 720, int h = 576) {
  cv::Mat m(h, w, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::rectangle(m, cv::Rect(36 * k, 100, 36, 72), cv::Scalar(220, 220, 220), cv::FILLED);
  return m;
}
int numberOf(const cv::Mat& mono) {  // column of the bright square at the sensor's 160 px, in frame units
  cv::Point at;
  cv::minMaxLoc(mono.row(30), nullptr, nullptr, nullptr, &at);
  return at.x / 8;  // 36 px of 720 = 8 px of 160
}
std::string tempDir() {
  char pattern[] = "/tmp/thermal_test_XXXXXX";
  return std::string(mkdtemp(pattern));
}
}  // namespace

TEST(ThermalCamera, SourceStrings) {
  EXPECT_EQ(parseSource("/dev/video0").kind, Source::DEVICE);
  EXPECT_EQ(parseSource("v4l2:/dev/v4l/by-id/grabber").kind, Source::DEVICE);
  EXPECT_EQ(parseSource("v4l2:/dev/v4l/by-id/grabber").path, "/dev/v4l/by-id/grabber");
  EXPECT_EQ(parseSource("/data/run/frame_%04d.png").kind, Source::IMAGE_SEQUENCE);
  EXPECT_EQ(parseSource("file:/data/run.avi").kind, Source::VIDEO_FILE);
  EXPECT_EQ(parseSource("file:/data/run.avi").path, "/data/run.avi");
  EXPECT_EQ(parseSource("run.avi").kind, Source::VIDEO_FILE);
}

TEST(ThermalCamera, GrabbedFramesBecomeSensorImages) {
  ImageOptions o;
  cv::Mat out;
  // Left half 200, right half 50, at 640x480 colour: 160x120 mono8 with the same halves.
  cv::Mat grab(480, 640, CV_8UC3, cv::Scalar(50, 50, 50));
  grab(cv::Rect(0, 0, 320, 480)).setTo(cv::Scalar(200, 200, 200));
  ASSERT_EQ(toThermalImage(grab, o, &out), FrameStatus::OK);
  EXPECT_EQ(out.cols, 160);
  EXPECT_EQ(out.rows, 120);
  EXPECT_EQ(out.type(), CV_8UC1);
  EXPECT_EQ(out.at<uint8_t>(60, 10), 200);
  EXPECT_EQ(out.at<uint8_t>(60, 150), 50);
  // 16-bit grey: 257 per level.
  cv::Mat g16(120, 160, CV_16UC1, cv::Scalar(257 * 100));
  g16(cv::Rect(0, 0, 80, 120)).setTo(cv::Scalar(257 * 30));
  ASSERT_EQ(toThermalImage(g16, o, &out), FrameStatus::OK);
  EXPECT_EQ(out.at<uint8_t>(5, 5), 30);
  EXPECT_EQ(out.at<uint8_t>(5, 100), 100);
  // BGRA and the sensor's own size pass unchanged.
  cv::Mat bgra(120, 160, CV_8UC4, cv::Scalar(0, 0, 0, 255));
  bgra(cv::Rect(0, 0, 10, 10)).setTo(cv::Scalar(255, 255, 255, 255));
  ASSERT_EQ(toThermalImage(bgra, o, &out), FrameStatus::OK);
  EXPECT_EQ(out.at<uint8_t>(0, 0), 255);
  EXPECT_EQ(out.at<uint8_t>(50, 50), 0);
}

TEST(ThermalCamera, RefusesWhatIsNotAnImage) {
  ImageOptions o;
  cv::Mat out;
  EXPECT_EQ(toThermalImage(cv::Mat(), o, &out), FrameStatus::EMPTY);
  EXPECT_EQ(toThermalImage(cv::Mat(576, 720, CV_8UC3, cv::Scalar(255, 0, 0)), o, &out), FrameStatus::NO_SIGNAL);
  cv::Mat noisy_black(576, 720, CV_8UC1, cv::Scalar(16));
  noisy_black.at<uint8_t>(3, 3) = 17;  // a grabber's black level with one flicker is still no signal
  EXPECT_EQ(toThermalImage(noisy_black, o, &out), FrameStatus::NO_SIGNAL);
  EXPECT_EQ(toThermalImage(cv::Mat(120, 160, CV_8UC2, cv::Scalar(1, 2)), o, &out), FrameStatus::UNSUPPORTED);
  EXPECT_EQ(toThermalImage(cv::Mat(120, 160, CV_32FC1, cv::Scalar(1)), o, &out), FrameStatus::UNSUPPORTED);
  EXPECT_TRUE(out.empty()) << "a refused frame left an image behind";
}

TEST(ThermalCamera, ImageSequenceInOrder) {
  const std::string dir = tempDir();
  for (int k = 0; k < 6; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/frame_%04d.png", k);
    ASSERT_TRUE(cv::imwrite(dir + name, numbered(k)));
  }
  cv::VideoCapture cap;
  std::string err;
  ASSERT_TRUE(open(parseSource(dir + "/frame_%04d.png"), CaptureOptions(), &cap, &err)) << err;
  cv::Mat grab, mono;
  for (int k = 0; k < 6; ++k) {
    ASSERT_TRUE(cap.read(grab)) << "frame " << k;
    ASSERT_EQ(toThermalImage(grab, ImageOptions(), &mono), FrameStatus::OK);
    EXPECT_EQ(numberOf(mono), k);
  }
  EXPECT_FALSE(cap.read(grab)) << "read past the end of the sequence";
  cv::VideoCapture missing;
  EXPECT_FALSE(open(parseSource(dir + "/none_%04d.png"), CaptureOptions(), &missing, &err));
  std::system(("rm -rf " + dir).c_str());
}

TEST(ThermalCamera, VideoFileInOrder) {
  const std::string dir = tempDir(), path = dir + "/run.avi";
  {
    cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0, cv::Size(720, 576));
    ASSERT_TRUE(w.isOpened()) << "OpenCV cannot write MJPEG AVI here";
    for (int k = 0; k < 8; ++k) w.write(numbered(k % 19));
  }
  cv::VideoCapture cap;
  std::string err;
  ASSERT_TRUE(open(parseSource("file:" + path), CaptureOptions(), &cap, &err)) << err;
  cv::Mat grab, mono;
  for (int k = 0; k < 8; ++k) {
    ASSERT_TRUE(cap.read(grab)) << "frame " << k;
    ASSERT_EQ(toThermalImage(grab, ImageOptions(), &mono), FrameStatus::OK);
    EXPECT_EQ(numberOf(mono), k);
  }
  std::system(("rm -rf " + dir).c_str());
}

TEST(ThermalCamera, NominalIntrinsicsFromTheFieldOfView) {
  double fx, fy, cx, cy;
  nominalIntrinsics(160, 120, 50.0, 37.0, &fx, &fy, &cx, &cy);
  EXPECT_NEAR(fx, 80.0 / std::tan(25.0 * M_PI / 180.0), 1e-9);  // 171.56
  EXPECT_NEAR(fx, 171.56, 0.01);
  EXPECT_NEAR(fy, 60.0 / std::tan(18.5 * M_PI / 180.0), 1e-9);
  EXPECT_DOUBLE_EQ(cx, 79.5);
  EXPECT_DOUBLE_EQ(cy, 59.5);
}
