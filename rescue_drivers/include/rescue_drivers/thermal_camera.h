// The ThermalEye 3600AS IR camera behind a frame grabber, ROS-free (OpenCV): where frames come from (a V4L2 device,
// a video file or an image sequence for replay) and what makes a grabbed frame a thermal image. The camera's
// sensor is 160x120 with grey proportional to temperature; its analog PAL signal reaches the host through a
// grabber at the grabber's size, so frames are brought back to the sensor's size; a grabber that lost the signal
// delivers uniform frames, which are not images of anything.
#pragma once

#include <string>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace rescue_drivers {
namespace thermal {

struct Source {
  enum Kind { DEVICE, VIDEO_FILE, IMAGE_SEQUENCE } kind = DEVICE;
  std::string path;
};
// "/dev/video0", "v4l2:/dev/video0" -> DEVICE; a path with a printf pattern ("dir/frame_%04d.png") ->
// IMAGE_SEQUENCE; any other path ("run.avi", "file:run.avi") -> VIDEO_FILE.
Source parseSource(const std::string& uri);

struct CaptureOptions {
  int grab_width = 0, grab_height = 0;  // size asked of a V4L2 grabber (0: the grabber's own)
  double fps = 30.0;                    // asked of a V4L2 grabber
};
// Opens the source; false and *error if it cannot be read.
bool open(const Source& s, const CaptureOptions& o, cv::VideoCapture* capture, std::string* error);

struct ImageOptions {
  int width = 160, height = 120;  // the sensor's resolution
  double min_spread = 2.0;        // grey levels: a frame whose standard deviation is below is "no signal"
};
enum class FrameStatus { OK, EMPTY, NO_SIGNAL, UNSUPPORTED };
const char* describe(FrameStatus s);
// A grabbed frame (8- or 16-bit, 1, 3 or 4 channels, any size) as a mono8 image at the sensor's resolution.
FrameStatus toThermalImage(const cv::Mat& grabbed, const ImageOptions& o, cv::Mat* mono8);

// A nominal pinhole model from the datasheet's field of view (50 x 37 deg), for when no calibration file exists.
void nominalIntrinsics(int width, int height, double hfov_deg, double vfov_deg, double* fx, double* fy, double* cx,
                       double* cy);

}  // namespace thermal
}  // namespace rescue_drivers
