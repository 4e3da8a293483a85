#include "rescue_drivers/thermal_camera.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace rescue_drivers {
namespace thermal {

Source parseSource(const std::string& uri) {
  Source s;
  auto strip = [&](const std::string& prefix) {
    if (uri.compare(0, prefix.size(), prefix) == 0) return uri.substr(prefix.size());
    return std::string();
  };
  if (!strip("v4l2:").empty()) return Source{Source::DEVICE, strip("v4l2:")};
  std::string path = strip("file:").empty() ? uri : strip("file:");
  if (path.compare(0, 10, "/dev/video") == 0) return Source{Source::DEVICE, path};
  if (path.find('%') != std::string::npos) return Source{Source::IMAGE_SEQUENCE, path};
  return Source{Source::VIDEO_FILE, path};
}

bool open(const Source& s, const CaptureOptions& o, cv::VideoCapture* capture, std::string* error) {
  capture->release();
  bool ok = false;
  try {
    switch (s.kind) {
      case Source::DEVICE:
        ok = capture->open(s.path, cv::CAP_V4L2);
        if (ok && o.grab_width > 0 && o.grab_height > 0) {
          capture->set(cv::CAP_PROP_FRAME_WIDTH, o.grab_width);
          capture->set(cv::CAP_PROP_FRAME_HEIGHT, o.grab_height);
        }
        if (ok && o.fps > 0) capture->set(cv::CAP_PROP_FPS, o.fps);
        break;
      case Source::IMAGE_SEQUENCE: ok = capture->open(s.path, cv::CAP_IMAGES); break;
      case Source::VIDEO_FILE: ok = capture->open(s.path, cv::CAP_ANY); break;
    }
  } catch (const cv::Exception& e) {
    if (error) *error = std::string("OpenCV: ") + e.what();
    return false;
  }
  if (!ok || !capture->isOpened()) {
    if (error) *error = "cannot open " + s.path;
    return false;
  }
  return true;
}

const char* describe(FrameStatus s) {
  switch (s) {
    case FrameStatus::OK: return "ok";
    case FrameStatus::EMPTY: return "empty frame";
    case FrameStatus::NO_SIGNAL: return "uniform frame (no video signal)";
    case FrameStatus::UNSUPPORTED: return "unsupported pixel format";
  }
  return "?";
}

FrameStatus toThermalImage(const cv::Mat& grabbed, const ImageOptions& o, cv::Mat* mono8) {
  if (grabbed.empty() || grabbed.cols < 2 || grabbed.rows < 2) return FrameStatus::EMPTY;
  cv::Mat grey;
  switch (grabbed.channels()) {
    case 1: grey = grabbed; break;
    case 3: cv::cvtColor(grabbed, grey, cv::COLOR_BGR2GRAY); break;
    case 4: cv::cvtColor(grabbed, grey, cv::COLOR_BGRA2GRAY); break;
    default: return FrameStatus::UNSUPPORTED;
  }
  if (grey.depth() == CV_16U)
    grey.convertTo(grey, CV_8U, 1.0 / 257.0);
  else if (grey.depth() != CV_8U)
    return FrameStatus::UNSUPPORTED;
  cv::Mat sized;
  if (grey.cols == o.width && grey.rows == o.height)
    sized = grey.clone();
  else
    cv::resize(grey, sized, cv::Size(o.width, o.height), 0, 0, grey.cols > o.width ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::Scalar mean, stddev;
  cv::meanStdDev(sized, mean, stddev);
  if (stddev[0] < o.min_spread) return FrameStatus::NO_SIGNAL;
  *mono8 = sized;
  return FrameStatus::OK;
}

void nominalIntrinsics(int width, int height, double hfov_deg, double vfov_deg, double* fx, double* fy, double* cx,
                       double* cy) {
  *fx = 0.5 * width / std::tan(0.5 * hfov_deg * M_PI / 180.0);
  *fy = 0.5 * height / std::tan(0.5 * vfov_deg * M_PI / 180.0);
  *cx = 0.5 * (width - 1);
  *cy = 0.5 * (height - 1);
}

}  // namespace thermal
}  // namespace rescue_drivers
