#include "rescue_victim/evidence.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rescue_victim {

namespace {
const char* const kTypeNames[kEvidenceTypes] = {"IR_HEAT",    "IR_MOTION",    "IR_FACE",
                                                "COLOR_SKIN", "COLOR_MOTION", "COLOR_FACE"};

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}
}  // namespace

const char* evidenceTypeName(int type) { return type >= 0 && type < kEvidenceTypes ? kTypeNames[type] : ""; }

int evidenceTypeFromName(const std::string& name) {
  for (int t = 0; t < kEvidenceTypes; ++t)
    if (name == kTypeNames[t]) return t;
  return -1;
}

std::vector<Blob> runLengthBlobs(const cv::Mat& mask, int min_pixels) {
  CV_Assert(mask.type() == CV_8UC1);
  struct Run {
    int row, begin, end;  // [begin, end)
  };
  std::vector<Run> runs;
  std::vector<int> row_start(mask.rows + 1, 0);
  for (int r = 0; r < mask.rows; ++r) {
    row_start[r] = static_cast<int>(runs.size());
    const uint8_t* p = mask.ptr<uint8_t>(r);
    for (int c = 0; c < mask.cols;) {
      if (!p[c]) {
        ++c;
        continue;
      }
      const int b = c;
      while (c < mask.cols && p[c]) ++c;
      runs.push_back({r, b, c});
    }
  }
  row_start[mask.rows] = static_cast<int>(runs.size());
  std::vector<int> parent(runs.size());
  std::iota(parent.begin(), parent.end(), 0);
  // Runs of adjacent rows touch (8-connected) when they overlap with one column of slack; both lists are sorted.
  for (int r = 1; r < mask.rows; ++r) {
    int a = row_start[r - 1];
    for (int b = row_start[r]; b < row_start[r + 1]; ++b) {
      while (a < row_start[r] && runs[a].end < runs[b].begin) ++a;
      for (int k = a; k < row_start[r] && runs[k].begin <= runs[b].end; ++k) {
        const int ra = findRoot(parent, k), rb = findRoot(parent, b);
        if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
      }
    }
  }
  std::vector<int> blob_of(runs.size(), -1);
  std::vector<Blob> blobs;
  std::vector<cv::Point> lo, hi;
  for (size_t i = 0; i < runs.size(); ++i) {
    const int root = findRoot(parent, static_cast<int>(i));
    if (blob_of[root] < 0) {
      blob_of[root] = static_cast<int>(blobs.size());
      blobs.push_back({});
      lo.emplace_back(runs[i].begin, runs[i].row);
      hi.emplace_back(runs[i].end, runs[i].row + 1);
    }
    const int k = blob_of[root];
    blobs[k].pixels += runs[i].end - runs[i].begin;
    lo[k].x = std::min(lo[k].x, runs[i].begin), lo[k].y = std::min(lo[k].y, runs[i].row);
    hi[k].x = std::max(hi[k].x, runs[i].end), hi[k].y = std::max(hi[k].y, runs[i].row + 1);
  }
  std::vector<Blob> out;
  for (size_t k = 0; k < blobs.size(); ++k) {
    if (blobs[k].pixels < min_pixels) continue;
    blobs[k].box = cv::Rect(lo[k], hi[k]);
    out.push_back(blobs[k]);
  }
  return out;
}

cv::Mat classifyYuv(const cv::Mat& bgr, const YuvClass& c) {
  CV_Assert(bgr.type() == CV_8UC3);
  cv::Mat yuv, mask;
  cv::cvtColor(bgr, yuv, cv::COLOR_BGR2YUV);
  cv::inRange(yuv, cv::Scalar(c.y_min, c.u_min, c.v_min), cv::Scalar(c.y_max, c.u_max, c.v_max), mask);
  return mask;
}

cv::Mat MotionDetector::update(const cv::Mat& gray, bool camera_moving) {
  CV_Assert(gray.type() == CV_8UC1);
  cv::Mat mask = cv::Mat::zeros(gray.size(), CV_8UC1);
  if (camera_moving || (!average_.empty() && average_.size() != gray.size())) {
    reset();
    return mask;
  }
  cv::Mat current;
  gray.convertTo(current, CV_32F);
  if (average_.empty()) {
    average_ = current;  // AVG_0: the first still frame is the background
    still_frames_ = 1;
    return mask;
  }
  cv::accumulateWeighted(current, average_, options_.beta);
  ++still_frames_;
  if (still_frames_ <= options_.settle_frames) return mask;
  cv::Mat diff;
  cv::absdiff(average_, current, diff);
  cv::compare(diff, options_.threshold, mask, cv::CMP_GT);
  return mask;
}

bool FaceDetector::load(const FaceOptions& options, std::string* error) {
  options_ = options;
  cascade_ = cv::CascadeClassifier();
  if (options.cascade.empty()) {
    if (error) *error = "no face cascade configured";
    return false;
  }
  try {
    if (!cascade_.load(options.cascade)) {
      if (error) *error = "cannot load the face cascade " + options.cascade;
      return false;
    }
  } catch (const cv::Exception& e) {
    if (error) *error = "cannot load the face cascade " + options.cascade + ": " + e.what();
    cascade_ = cv::CascadeClassifier();
    return false;
  }
  return true;
}

std::vector<cv::Rect> FaceDetector::detect(const cv::Mat& gray) const {
  std::vector<cv::Rect> all;
  if (!loaded() || gray.empty()) return all;
  cv::Mat eq;
  cv::equalizeHist(gray, eq);
  std::vector<int> rotations = options_.rotations;
  if (options_.rotations_per_frame > 0 && options_.rotations_per_frame < static_cast<int>(rotations.size())) {
    rotations.clear();
    for (int k = 0; k < options_.rotations_per_frame; ++k)
      rotations.push_back(options_.rotations[(next_rotation_ + k) % options_.rotations.size()]);
    next_rotation_ = (next_rotation_ + options_.rotations_per_frame) % options_.rotations.size();
  }
  for (int rotation : rotations) {
    cv::Mat img;  // a new buffer: rotating a square image into a header of eq would overwrite eq
    if (rotation == 0) img = eq;
    if (rotation == 90) cv::rotate(eq, img, cv::ROTATE_90_CLOCKWISE);
    if (rotation == -90) cv::rotate(eq, img, cv::ROTATE_90_COUNTERCLOCKWISE);
    if (rotation != 0 && rotation != 90 && rotation != -90) continue;
    std::vector<cv::Rect> found;
    cascade_.detectMultiScale(img, found, options_.scale_factor, options_.min_neighbors, 0,
                              cv::Size(options_.min_size, options_.min_size));
    for (const cv::Rect& r : found) {
      // Back into the input image: clockwise maps (x, y) -> (H - 1 - y, x); counter-clockwise (y, W - 1 - x).
      if (rotation == 90)
        all.emplace_back(r.y, eq.rows - r.x - r.width, r.height, r.width);
      else if (rotation == -90)
        all.emplace_back(eq.cols - r.y - r.height, r.x, r.height, r.width);
      else
        all.push_back(r);
    }
  }
  // One face found in two rotations is one frame: keep the first of any pair overlapping by more than half.
  std::vector<cv::Rect> merged;
  for (const cv::Rect& r : all) {
    bool dup = false;
    for (const cv::Rect& m : merged) {
      const double inter = (r & m).area();
      if (inter > 0.5 * std::min(r.area(), m.area())) dup = true;
    }
    if (!dup) merged.push_back(r);
  }
  return merged;
}

PinholeCamera PinholeCamera::fromFov(int width, int height, double horizontal_fov) {
  PinholeCamera c;
  c.width = width, c.height = height;
  c.cx = 0.5 * width, c.cy = 0.5 * height;
  c.fx = c.fy = c.cx / std::tan(0.5 * horizontal_fov);
  return c;
}

Eigen::Vector3d registerPixel(const PinholeCamera& camera, double u, double v,
                              const std::vector<Eigen::Vector3d>& scan_points, double max_bearing_gap) {
  const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  if (!camera.valid()) return nan;
  // The ray in the colour camera frame (the thermal camera sits beside it).
  const Eigen::Vector3d d = camera.pose.linear() * camera.ray(u, v);
  const Eigen::Vector3d o = camera.pose.translation();
  const double bearing = std::atan2(d.x(), d.z());
  double best_gap = max_bearing_gap, best_rho = -1.0;
  for (const Eigen::Vector3d& p : scan_points) {
    if (!p.allFinite() || p.z() <= 0.0) continue;
    const double gap = std::abs(std::atan2(p.x(), p.z()) - bearing);
    if (gap <= best_gap) best_gap = gap, best_rho = std::hypot(p.x(), p.z());
  }
  const double dh = std::hypot(d.x(), d.z());
  if (best_rho <= 0.0 || dh < 1e-9) return nan;
  return o + d * (best_rho / dh);
}

Eigen::Vector3d registerBox(const PinholeCamera& camera, const cv::Rect& box,
                            const std::vector<Eigen::Vector3d>& scan_points, double percentile,
                            double max_bearing_gap) {
  if (!camera.valid()) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const double uc = box.x + 0.5 * box.width, vc = box.y + 0.5 * box.height;
  auto bearingOf = [&](double u) {
    const Eigen::Vector3d d = camera.pose.linear() * camera.ray(u, vc);
    return std::atan2(d.x(), d.z());
  };
  const double b0 = bearingOf(box.x) - max_bearing_gap, b1 = bearingOf(box.x + box.width) + max_bearing_gap;
  std::vector<double> rho;
  for (const Eigen::Vector3d& p : scan_points) {
    if (!p.allFinite() || p.z() <= 0.0) continue;
    const double b = std::atan2(p.x(), p.z());
    if (b >= std::min(b0, b1) && b <= std::max(b0, b1)) rho.push_back(std::hypot(p.x(), p.z()));
  }
  if (rho.empty()) return registerPixel(camera, uc, vc, scan_points);
  const size_t k = std::min(rho.size() - 1, static_cast<size_t>(percentile * rho.size()));
  std::nth_element(rho.begin(), rho.begin() + k, rho.end());
  const Eigen::Vector3d d = camera.pose.linear() * camera.ray(uc, vc);
  const double dh = std::hypot(d.x(), d.z());
  if (dh < 1e-9) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  return camera.pose.translation() + d * (rho[k] / dh);
}

EvidenceExtractor::EvidenceExtractor(const ExtractorOptions& options)
    : options_(options), color_motion_(options.motion), thermal_motion_(options.motion) {}

bool EvidenceExtractor::loadFaces(std::string* error) { return faces_.load(options_.face, error); }

std::vector<Evidence> EvidenceExtractor::extract(const cv::Mat& bgr, const cv::Mat& thermal, bool camera_moving,
                                                 std::string* warning) {
  std::vector<Evidence> out;
  std::string warn;
  cv::Mat gray;
  auto add = [&](int type, const std::vector<Blob>& blobs, const cv::Mat& channel) {
    for (const Blob& b : blobs) {
      Evidence e;
      e.type = type, e.box = e.box_color = b.box, e.pixels = b.pixels;
      e.mean_value = cv::mean(channel(b.box))[0];
      out.push_back(e);
    }
  };
  auto addFaces = [&](int type, const std::vector<cv::Rect>& faces, const cv::Mat& channel) {
    std::vector<Blob> blobs;
    for (const cv::Rect& r : faces) blobs.push_back({r, r.area()});
    add(type, blobs, channel);
  };
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    warn += "colour image missing or not 8-bit BGR; ";
  } else {
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    add(COLOR_SKIN, runLengthBlobs(classifyYuv(bgr, options_.skin), options_.min_blob_pixels), gray);
    add(COLOR_MOTION, runLengthBlobs(color_motion_.update(gray, camera_moving), options_.min_blob_pixels), gray);
    addFaces(COLOR_FACE, faces_.detect(gray), gray);
  }
  if (!thermal.empty()) {
    if (thermal.type() != CV_8UC1) {
      warn += "thermal image is not 8-bit mono; ";
    } else {
      cv::Scalar mean, stddev;
      cv::meanStdDev(thermal, mean, stddev);
      if (stddev[0] < options_.uniform_thermal_stddev) {
        warn += "thermal image is uniform (no signal); ";
        thermal_motion_.reset();
      } else {
        cv::Mat heat;
        cv::inRange(thermal, options_.heat_min, options_.heat_max, heat);
        add(IR_HEAT, runLengthBlobs(heat, options_.min_thermal_blob_pixels), thermal);
        add(IR_MOTION, runLengthBlobs(thermal_motion_.update(thermal, camera_moving), options_.min_thermal_blob_pixels),
            thermal);
        if (options_.faces_on_thermal) addFaces(IR_FACE, faces_.detect(thermal), thermal);
      }
    }
  }
  if (warning) *warning = warn;
  return out;
}

void EvidenceExtractor::observe(const cv::Mat& bgr, const cv::Mat& thermal, bool camera_moving) {
  if (!bgr.empty() && bgr.type() == CV_8UC3) {
    cv::Mat gray;
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    color_motion_.update(gray, camera_moving);
  }
  if (!thermal.empty() && thermal.type() == CV_8UC1) thermal_motion_.update(thermal, camera_moving);
}

void EvidenceExtractor::place(std::vector<Evidence>* frames, const PinholeCamera& color, const PinholeCamera& thermal,
                              const std::vector<Eigen::Vector3d>& scan_points) const {
  for (Evidence& e : *frames) {
    const PinholeCamera& cam = isThermalType(e.type) ? thermal : color;
    if (isThermalType(e.type)) {
      // Corners through the thermal camera's rays into the colour image (far-field: the cameras' baseline is a
      // few centimetres, small against the metres to a victim).
      auto toColor = [&](double u, double v) {
        const Eigen::Vector3d d = thermal.pose.linear() * thermal.ray(u, v);
        return cv::Point2d(color.cx + color.fx * d.x() / d.z(), color.cy + color.fy * d.y() / d.z());
      };
      const cv::Point2d a = toColor(e.box.x, e.box.y), b = toColor(e.box.x + e.box.width, e.box.y + e.box.height);
      cv::Rect r(
          cv::Point(static_cast<int>(std::floor(std::min(a.x, b.x))), static_cast<int>(std::floor(std::min(a.y, b.y)))),
          cv::Point(static_cast<int>(std::ceil(std::max(a.x, b.x))), static_cast<int>(std::ceil(std::max(a.y, b.y)))));
      e.box_color = r & cv::Rect(0, 0, color.width, color.height);
    } else {
      e.box_color = e.box;
    }
    e.center = registerBox(cam, e.box, scan_points);
    e.range = e.center.norm();
    if (e.placed()) {
      e.width_m = e.box_color.width * e.range / color.fx;
      e.height_m = e.box_color.height * e.range / color.fy;
    }
  }
}

}  // namespace rescue_victim
