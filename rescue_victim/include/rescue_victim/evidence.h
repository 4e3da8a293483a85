// Evidence extraction (thesis 7.2, SPEC.md 6.2): skin and heat by colour-space thresholds with run-length blobs,
// motion by background subtraction against a running average, faces by OpenCV's Haar cascades. ROS-free.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace rescue_victim {

// Same numbering as rescue_msgs/EvidenceFrame.
enum EvidenceType : int { IR_HEAT = 0, IR_MOTION = 1, IR_FACE = 2, COLOR_SKIN = 3, COLOR_MOTION = 4, COLOR_FACE = 5 };
constexpr int kEvidenceTypes = 6;
const char* evidenceTypeName(int type);             // "IR_HEAT", ...; "" if out of range
int evidenceTypeFromName(const std::string& name);  // -1 if unknown
inline bool isThermalType(int type) { return type >= IR_HEAT && type <= IR_FACE; }

// A connected region of a binary mask: bounding box and number of set pixels.
struct Blob {
  cv::Rect box;
  int pixels = 0;
};

// Blobs of the non-zero pixels of a CV_8UC1 mask, 8-connected, with at least min_pixels pixels. The mask is encoded
// row by row into runs and overlapping runs of adjacent rows are merged with a union-find, as CMVision (Bruce et al.
// 2000, the thesis's segmenter) does: the cost grows with the number of runs, not of pixels.
std::vector<Blob> runLengthBlobs(const cv::Mat& mask, int min_pixels);

// A class as an axis-aligned box in YUV (CMVision's threshold classes). Values 0..255.
struct YuvClass {
  int y_min = 0, y_max = 255, u_min = 0, u_max = 255, v_min = 0, v_max = 255;
};
// Pixels of a BGR image inside the class (255) or not (0).
cv::Mat classifyYuv(const cv::Mat& bgr, const YuvClass& c);

struct MotionOptions {
  double beta = 0.05;     // running-average rate: AVG_t = (1 - beta) AVG_{t-1} + beta I_t
  double threshold = 25;  // grey levels of |AVG_t - I_t| that count as motion
  int settle_frames = 3;  // frames after the robot stopped before motion is reported (the average is new)
};

// Background subtraction against a running average (SPEC.md 6.2). The background is only valid while the camera
// stands still, so a moving robot resets it (ego-motion gating) and no motion is reported until it has settled.
class MotionDetector {
 public:
  explicit MotionDetector(const MotionOptions& options = MotionOptions()) : options_(options) {}
  // A CV_8UC1 mask of moving pixels (all zero while moving or settling). gray must be CV_8UC1.
  cv::Mat update(const cv::Mat& gray, bool camera_moving);
  void reset() { average_.release(), still_frames_ = 0; }
  bool ready() const { return !average_.empty() && still_frames_ > options_.settle_frames; }

 private:
  MotionOptions options_;
  cv::Mat average_;  // CV_32F
  int still_frames_ = 0;
};

struct FaceOptions {
  std::string cascade = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_alt2.xml";  // Debian opencv-data
  double scale_factor = 1.2;               // image pyramid step (1.1 finds a few more faces at twice the cost)
  int min_neighbors = 3;                   // detections that must overlap
  int min_size = 16;                       // px, smallest face
  std::vector<int> rotations{0, 90, -90};  // deg: the cascade knows upright faces only; victims lie in any pose
  // Rotations searched per image, cycling through the list (0: all each time). On a camera stream 1 covers every
  // rotation each third frame at a third of the cost (the cascade is most of the pipeline's time).
  int rotations_per_frame = 0;
};

// Viola-Jones faces on the image and on its rotations; detections of several rotations of one face are merged.
class FaceDetector {
 public:
  bool load(const FaceOptions& options, std::string* error);
  bool loaded() const { return !cascade_.empty(); }
  std::vector<cv::Rect> detect(const cv::Mat& gray) const;  // boxes in the input image

 private:
  FaceOptions options_;
  mutable cv::CascadeClassifier cascade_;
  mutable size_t next_rotation_ = 0;
};

// A pinhole camera: optical frame z forward, x right, y down. pose: this camera in the colour camera's optical frame.
struct PinholeCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  bool valid() const { return fx > 0 && fy > 0 && width > 0 && height > 0; }
  Eigen::Vector3d ray(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }
  // From a horizontal field of view with the principal point at the centre.
  static PinholeCamera fromFov(int width, int height, double horizontal_fov);
};

// One evidence frame (SPEC.md 6.2): a box in its own image, the box mapped into the colour image (where the area
// metric and the crops are taken) and the real-world centre in the colour camera's optical frame (NaN if no range).
struct Evidence {
  int type = IR_HEAT;
  cv::Rect box;
  int pixels = 0;
  cv::Rect box_color;
  Eigen::Vector3d center = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double range = std::numeric_limits<double>::quiet_NaN();  // m, distance of the centre from the colour camera
  double width_m = 0.0, height_m = 0.0;  // m, real-world extent of the box at its range (0 if not placed)
  double mean_value = 0.0;               // 0..255, mean of the source channel inside the frame (thermal: temperature)
  bool placed() const { return center.allFinite(); }
};

struct ExtractorOptions {
  // Skin tones under indoor light: saturated (not the grey-brown floor), U <= 113 (not dusty brick, U ~ 118).
  YuvClass skin{60, 235, 85, 113, 145, 185};
  int heat_min = 140;  // thermal luminance (0..255 = 10..50 deg C): 140 = 30.4 deg C, cooler than skin
  int heat_max = 255;
  int min_blob_pixels = 20;             // px in the colour image
  int min_thermal_blob_pixels = 6;      // px in the thermal image (a quarter of the colour resolution)
  double uniform_thermal_stddev = 1.0;  // grey levels: a thermal image this flat carries no signal
  bool faces_on_thermal = false;        // the cascade knows visible faces; on thermal images it finds (almost) none
  MotionOptions motion;
  FaceOptions face;
};

// Range of a point seen in the colour camera along a pixel's ray, from a horizontal scan (points in the colour
// camera's optical frame): the scan point nearest in bearing, within max_bearing_gap rad, gives the horizontal
// distance. NaN if there is none.
Eigen::Vector3d registerPixel(const PinholeCamera& camera, double u, double v,
                              const std::vector<Eigen::Vector3d>& scan_points, double max_bearing_gap = 0.05);

// Range of a box: of the scan points whose bearing falls within the box's horizontal extent (plus max_bearing_gap),
// the `percentile` of their horizontal distances (the evidence lies on the nearest surface in the box, not on the
// wall behind an arm), along the ray of the box's centre. Falls back to registerPixel when no point is in the span.
Eigen::Vector3d registerBox(const PinholeCamera& camera, const cv::Rect& box,
                            const std::vector<Eigen::Vector3d>& scan_points, double percentile = 0.2,
                            double max_bearing_gap = 0.02);

// The six evidence types from one synchronised colour/thermal pair.
class EvidenceExtractor {
 public:
  explicit EvidenceExtractor(const ExtractorOptions& options = ExtractorOptions());
  bool loadFaces(std::string* error);  // the cascade of options.face
  // bgr: CV_8UC3 colour image; thermal: CV_8UC1 (may be empty). Returns frames with boxes; problems (a uniform
  // thermal image, a wrong size) in *warning, the affected evidence left out.
  std::vector<Evidence> extract(const cv::Mat& bgr, const cv::Mat& thermal, bool camera_moving,
                                std::string* warning = nullptr);
  // Only the motion background of a frame (the earlier frames of a sequence): no segmentation, no faces.
  void observe(const cv::Mat& bgr, const cv::Mat& thermal, bool camera_moving);
  // Boxes into the colour image and centres from the scan; cameras must be valid.
  void place(std::vector<Evidence>* frames, const PinholeCamera& color, const PinholeCamera& thermal,
             const std::vector<Eigen::Vector3d>& scan_points) const;
  void resetMotion() { color_motion_.reset(), thermal_motion_.reset(); }
  const ExtractorOptions& options() const { return options_; }

 private:
  ExtractorOptions options_;
  MotionDetector color_motion_, thermal_motion_;
  FaceDetector faces_;
};

}  // namespace rescue_victim
