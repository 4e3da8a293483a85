// Incremental grid-based scan matcher after Haehnel (thesis 3.2.2, SPEC 3.3). ROS-free: Eigen only.
//
// The local map is a likelihood field rasterised from the last n keyframe scans. Each new scan is matched against it
// from the odometry prediction: a correlative search over a window on a coarse field finds the basin, Gauss-Newton on
// the bilinearly interpolated fine field refines the pose, and the inverse Hessian gives the match covariance. The
// match k_t is fused with the odometry prediction l_t by information weighting (eqs 3.8, 3.9), so a scan that
// constrains only some directions (a corridor) corrects only those. Scans with too little structure (mostly far
// readings, too few points, a near-singular Hessian) fall back to odometry. An absolute heading (an IMU's gyro and
// compass) may aid each scan: a matcher integrates increments, so its heading drifts, while an IMU-aided heading does
// not, and over hundreds of metres a fraction of a degree of drift is metres of lateral error.
#pragma once

#include <deque>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rescue_slam/dead_reckoning.h"

namespace rescue_slam {

struct LaserScan2D {
  double angle_min = 0.0;        // rad, bearing of ranges[0] in the laser frame
  double angle_increment = 0.0;  // rad between consecutive readings
  double range_min = 0.0;        // m, shorter readings are invalid
  double range_max = 0.0;        // m, readings at or beyond are "far" (no return)
  std::vector<float> ranges;     // m; NaN / inf / out of [range_min, range_max) are not used
};

struct ScanMatcherOptions {
  int local_map_scans = 20;  // n keyframe scans in the local map (SPEC 3.3: n = 20)
  // Revisits: older keyframes within revisit_radius of the current pose join the local map (at most
  // revisit_keyframes of them, nearest first), so a robot back in an area it mapped earlier matches against that map
  // and does not accumulate drift there. 0 disables (a purely incremental matcher over the last n scans).
  double revisit_radius = 8.0;  // m
  int revisit_keyframes = 30;
  double archive_spacing = 0.5;       // m between keyframes kept for revisits
  double keyframe_distance = 0.20;    // m travelled since the last keyframe before a scan becomes one
  double keyframe_angle = 0.0873;     // rad (5 deg) turned since the last keyframe before a scan becomes one
  double cell_size = 0.025;           // m, fine likelihood-field cell (SPEC 3.3: 2.5 cm)
  double hit_sigma = 0.04;            // m, std of the fine likelihood field around map points
  double coarse_cell_size = 0.05;     // m, cell of the coarse field used by the correlative search
  double coarse_hit_sigma = 0.10;     // m, std of the coarse field
  double max_usable_range = 20.0;     // m; longer readings count as far readings
  double point_spacing = 0.04;        // m, minimum spacing of the scan points used for matching
  double join_distance = 0.15;        // m, map points of one scan closer than this are joined into wall segments
  double search_xy = 0.20;            // m, half-width of the correlative search window (SPEC 3.3: +-0.2 m)
  double search_theta = 0.1745;       // rad, half-width of the window in heading (SPEC 3.3: +-10 deg)
  double search_step_theta = 0.0175;  // rad (1 deg) between headings tried
  // The heading window grows with the odometry's turn since the last scan: odometry on a fast-turning skid-steer or
  // differential robot errs by a good fraction of the turn (CSAIL: 46 deg reported for a 22 deg turn).
  double search_theta_per_turn = 0.5;  // rad of window per rad turned
  // A match that fits worse than retry_score is searched again over +-search_theta_wide: IMU yaw jumps where
  // magnetic fields disturb the compass (steel, cables) can put the prediction 20 degrees off at once.
  double retry_score = 0.6;        // mean field value (0..1)
  double search_theta_wide = 0.6;  // rad (34 deg)
  int gauss_newton_iterations = 10;
  double max_far_fraction = 0.6;            // reject a scan with more far readings than this (SPEC 3.3)
  int min_points = 20;                      // reject a scan with fewer usable points
  double min_score = 0.25;                  // reject a match whose mean field value (0..1) at the points is lower
  double min_hessian_eigenvalue = 1.0;      // reject a match whose Gauss-Newton Hessian is this close to singular
  double match_sigma_xy_floor = 0.005;      // m, lower bound on the match's position std
  double match_sigma_theta_floor = 0.0017;  // rad (0.1 deg), lower bound on the match's heading std
  double match_covariance_scale = 1.0;      // multiplies the inverse-Hessian covariance of a match
  // Scan points closer together than this share their errors (the map's wall they fall on is off by the same amount
  // for all of them), so the inverse-Hessian covariance, which takes every point as an independent measurement, is
  // scaled by points / groups, a group being the points in one cell of this size (0: every point independent).
  double residual_correlation_length = 1.0;  // m
  // An absolute heading whose innovation lies beyond this many sigmas (of the pose's and the heading's spreads) is
  // not used: an undetected magnetic disturbance must not turn the matcher.
  double absolute_heading_gate_sigmas = 5.0;
  Eigen::Vector3d laser_pose = Eigen::Vector3d::Zero();  // laser in the base frame (x m, y m, yaw rad)
};

// The base's heading in the matcher's frame from an absolute source (an IMU's heading filter, turned into that
// frame), at the scan's stamp.
struct HeadingObservation {
  double heading = 0.0;   // rad
  double variance = 0.0;  // rad^2; <= 0 or non-finite: not used
};

// Points / groups, a group being the points in one cell of side `length` (m): how many times the inverse-Hessian
// covariance of a fit that takes every point as independent is too small when errors are shared within a group.
// 1 when length <= 0 or there are no points.
double pointGroupInflation(const std::vector<Eigen::Vector2d>& points, double length);

enum class ScanMatchStatus {
  FIRST_SCAN,      // the scan started the local map
  MATCHED,         // matched and fused with odometry
  FAR_READINGS,    // too many far readings: odometry only
  TOO_FEW_POINTS,  // too few usable points: odometry only
  POOR_MATCH,      // the best match fits the map badly or is degenerate: odometry only
};
const char* toString(ScanMatchStatus status);

struct ScanMatchResult {
  ScanMatchStatus status = ScanMatchStatus::FIRST_SCAN;
  Pose2D pose;                                           // fused pose of the base in the matcher's (odom) frame
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of pose, accumulated like dead reckoning
  Eigen::Vector3d increment = Eigen::Vector3d::Zero();   // fused motion since the previous scan, in its base frame
  Eigen::Matrix3d increment_covariance = Eigen::Matrix3d::Zero();
  Eigen::Vector3d match_correction = Eigen::Vector3d::Zero();  // match minus odometry prediction (m, m, rad)
  double score = 0.0;                                          // mean fine-field value at the scan points (0..1)
  double far_fraction = 0.0;                                   // share of readings with no return
  int points = 0;                                              // scan points used
  bool keyframe = false;                                       // the scan joined the local map
  bool wide_search = false;                                    // the match came from the wide heading search
  bool heading_used = false;                                   // an absolute heading corrected the pose
  bool heading_rejected = false;                               // an absolute heading failed the gate
  double heading_correction = 0.0;                             // rad, what the absolute heading turned the pose by
};

// A likelihood field: exp(-d^2 / (2 sigma^2)) of the distance d to the nearest map point, truncated at 3 sigma.
class LikelihoodField {
 public:
  // Covers the bounding box of points plus margin (m). Consecutive points closer than join_distance are joined by a
  // segment, so a wall sampled at a few centimetres gives a smooth ridge, not a row of bumps that would pull a
  // match along the wall (and fake information there).
  void build(const std::vector<Eigen::Vector2d>& points, double cell_size, double sigma, double margin,
             double join_distance = 0.0);
  // Bilinear value and gradient (per m) at p; 0 outside.
  double value(const Eigen::Vector2d& p, Eigen::Vector2d* gradient = nullptr) const;
  // Value of the cell containing p (no interpolation); 0 outside.
  float cellValue(double x, double y) const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  double cell_ = 0.05, ox_ = 0.0, oy_ = 0.0;
  int width_ = 0, height_ = 0;
  std::vector<float> data_;
};

class ScanMatcher {
 public:
  explicit ScanMatcher(const ScanMatcherOptions& options = ScanMatcherOptions(), const Pose2D& start = Pose2D());

  // One scan, with the odometry increment since the previous scan (in the previous base frame) and its covariance,
  // and optionally an absolute heading at the scan's stamp.
  ScanMatchResult update(const LaserScan2D& scan, const Eigen::Vector3d& odometry_increment,
                         const Eigen::Matrix3d& odometry_increment_covariance,
                         const HeadingObservation* heading = nullptr);

  const Pose2D& pose() const { return pose_; }
  const Eigen::Matrix3d& covariance() const { return covariance_; }
  const ScanMatcherOptions& options() const { return o_; }
  // Points of the local map, in the matcher's frame.
  std::vector<Eigen::Vector2d> localMapPoints() const;

  // Scan points in the base frame (subsampled to point_spacing); sets far_fraction and the count of valid readings.
  std::vector<Eigen::Vector2d> scanPoints(const LaserScan2D& scan, double* far_fraction) const;
  // Refines pose (base in the field's frame) to fit points to field by Gauss-Newton. Returns the mean field value
  // at the points and the Hessian of the least-squares problem (residual 1 - field).
  double refine(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points, Eigen::Vector3d* pose,
                Eigen::Matrix3d* hessian, double* residual_variance) const;
  // Best pose on a grid of poses around centre (correlative search on field).
  Eigen::Vector3d search(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points,
                         const Eigen::Vector3d& centre, double theta_window) const;

 private:
  struct Keyframe {
    Eigen::Vector3d pose;
    std::vector<Eigen::Vector2d> points;  // in the matcher's frame
    double stamp_index = 0.0;             // order of creation
  };
  void addKeyframe(const Eigen::Vector3d& pose, const std::vector<Eigen::Vector2d>& base_points);
  // Corrects pose_ / covariance_ by an absolute heading (see update); fills the result's heading fields.
  void correctHeading(const HeadingObservation& heading, ScanMatchResult* res);
  void rebuildFields();

  ScanMatcherOptions o_;
  Pose2D pose_;
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Zero();
  std::deque<Keyframe> keyframes_;
  std::vector<Keyframe> archive_;    // older keyframes, archive_spacing apart, for revisits
  size_t archived_upto_ = 0;         // keyframes pushed so far (archive bookkeeping)
  std::vector<size_t> revisit_set_;  // archive indices in the current fields
  void selectRevisits(const Eigen::Vector3d& pose);
  LikelihoodField fine_, coarse_;
  bool fields_stale_ = true;
};

}  // namespace rescue_slam
