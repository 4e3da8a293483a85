// Visual odometry of the tracked Lurker (thesis 3.4, SPEC 3.4): KLT features tracked over several frames of a
// side-looking camera, pitch rotation removed by sampled perpendicular-bisector intersections (Algorithm 1), each
// multi-frame tracking classified forward / backward / none by a tile-coding classifier trained offline, a weighted
// vote per frame, the distance from the commanded speed and the heading from the IMU. ROS-free: OpenCV and Eigen.
#pragma once

#include <array>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "rescue_slam/dead_reckoning.h"

namespace rescue_slam {

enum class Motion { NONE = 0, FORWARD = 1, BACKWARD = 2 };
const char* toString(Motion m);

// One multi-frame tracking: a feature followed from frame i to frame k, replaced by the vector d_ik with weight k - i.
struct Tracking {
  cv::Point2f start, end;  // px
  int frames = 0;          // k - i
};

// Tile coding (thesis 3.4.3): m overlaid tilings of the feature space (x, y, length, angle), each randomly offset.
// Each tile holds P(c) for the three classes; the per-tile update w <- w + (p - w) / m makes the sum over the m
// active tiles a normalised probability.
struct TileCodingOptions {
  int tilings = 8;           // m
  int bins = 6;              // tiles per dimension per tiling
  double max_length = 60.0;  // px; longer vectors fall into the last length tile
  uint32_t seed = 7;         // tiling offsets
};

class TileCodingClassifier {
 public:
  TileCodingClassifier(int image_width = 320, int image_height = 240,
                       const TileCodingOptions& options = TileCodingOptions());
  void train(const Tracking& t, Motion label);
  std::array<double, 3> probabilities(const Tracking& t) const;  // NONE, FORWARD, BACKWARD
  Motion classify(const Tracking& t) const;
  // Plain text: a header with the options and image size, then the weights. Throws std::runtime_error on bad files.
  void save(const std::string& path) const;
  static TileCodingClassifier load(const std::string& path);
  size_t trainedSamples() const { return samples_; }

 private:
  void tiles(const Tracking& t, std::vector<size_t>* out) const;
  int width_, height_;
  TileCodingOptions o_;
  std::vector<std::array<double, 4>> offsets_;  // per tiling, in tile units
  std::vector<std::array<float, 3>> weights_;   // tilings x bins^4
  size_t samples_ = 0;
};

struct RotationFilterOptions {
  int samples = 200;               // n random pairs (SPEC 3.4 suggestion)
  double bin_size = 8.0;           // px, histogram of rotation centres
  double min_determinant = 1e-3;   // skip near-parallel bisectors (unit directions)
  int min_centres = 10;            // lambda (thesis): fewer centres found -> no correction
  double min_vector_length = 2.0;  // px; shorter trackings have no direction to speak of
};

struct RotationEstimate {
  bool valid = false;
  cv::Point2f centre;
  double angle = 0.0;  // rad, counter-clockwise in the image
  int centres = 0;     // intersections inside the image
};

// Algorithm 1: the rotation centre as the histogram peak of perpendicular-bisector intersections, and the mean angle.
RotationEstimate estimateRotation(const std::vector<Tracking>& trackings, const cv::Size& image,
                                  const RotationFilterOptions& options, std::mt19937* rng);
// Eq 3.12: rotate every end point back by the estimated angle about the centre.
void derotate(const RotationEstimate& r, std::vector<Tracking>* trackings);

struct VisualOdometryOptions {
  int max_features = 150;  // goodFeaturesToTrack corners kept
  int min_features = 60;   // re-detect when fewer are tracked
  double feature_quality = 0.01;
  double feature_min_distance = 8.0;  // px
  int lk_window = 21;                 // px, pyramidal Lucas-Kanade window
  int lk_levels = 3;
  double max_lk_error = 30.0;  // drop a feature whose LK residual is larger
  // A tracking restarts after this many frames: long enough to average jitter out, short enough that a stop shows
  // within 0.4 s at 10 Hz (8 frames: 90.6 % of frames right on bench/visual_odometry, 4: 94.3 %, 2: 89.0 %).
  int max_track_frames = 4;
  bool rotation_filter = true;
  RotationFilterOptions rotation;
  double sigma_d = 0.15;     // m/sqrt(m): distance noise (SPEC 4.3: VO errs 13-22 cm/m in 3D, Table 3.2)
  MotionNoiseOptions noise;  // heading noise of the IMU increments
};

struct VisualOdometryFrame {
  Motion motion = Motion::NONE;
  std::array<double, 3> votes{};  // weighted votes NONE, FORWARD, BACKWARD (eq 3.15)
  int trackings = 0;
  RotationEstimate rotation;
  double d = 0.0;      // m, eq 3.16
  double alpha = 0.0;  // rad, IMU yaw increment
  Pose2D pose;         // eq 3.17
};

class VisualOdometry {
 public:
  VisualOdometry(const TileCodingClassifier& classifier,
                 const VisualOdometryOptions& options = VisualOdometryOptions());
  // One grey frame at stamp (s); speed is the commanded translational speed v_T (m/s, magnitude); yaw the IMU's
  // absolute yaw (rad) or NaN when there is none.
  VisualOdometryFrame update(const cv::Mat& grey, double stamp, double speed, double yaw);
  // The trackings of the last frame after rotation filtering (for training the classifier).
  const std::vector<Tracking>& trackings() const { return last_; }
  const KalmanDeadReckoning& filter() const { return filter_; }

 private:
  struct Feature {
    cv::Point2f start, current;
    int frames = 0;
  };
  TileCodingClassifier classifier_;
  VisualOdometryOptions o_;
  cv::Mat previous_;
  std::vector<Feature> features_;
  std::vector<Tracking> last_;
  double last_stamp_ = 0.0;
  bool have_yaw_ = false;
  double last_yaw_ = 0.0;
  KalmanDeadReckoning filter_;
  std::mt19937 rng_{12345};
};

}  // namespace rescue_slam
