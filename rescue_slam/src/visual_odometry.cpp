#include "rescue_slam/visual_odometry.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace rescue_slam {

const char* toString(Motion m) {
  switch (m) {
    case Motion::NONE: return "none";
    case Motion::FORWARD: return "forward";
    case Motion::BACKWARD: return "backward";
  }
  return "?";
}

// --- Tile coding ------------------------------------------------------------------------------------------------

TileCodingClassifier::TileCodingClassifier(int w, int h, const TileCodingOptions& o) : width_(w), height_(h), o_(o) {
  std::mt19937 rng(o_.seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int t = 0; t < o_.tilings; ++t) offsets_.push_back({uni(rng), uni(rng), uni(rng), uni(rng)});
  const size_t per = static_cast<size_t>(o_.bins + 1) * (o_.bins + 1) * (o_.bins + 1) * (o_.bins + 1);
  // Uninformed prior: every class equally likely until trained.
  weights_.assign(per * o_.tilings, {1.0f / (3 * o_.tilings), 1.0f / (3 * o_.tilings), 1.0f / (3 * o_.tilings)});
}

void TileCodingClassifier::tiles(const Tracking& t, std::vector<size_t>* out) const {
  const double dx = t.end.x - t.start.x, dy = t.end.y - t.start.y;
  const double f[4] = {
      std::clamp(double(t.start.x) / width_, 0.0, 0.999), std::clamp(double(t.start.y) / height_, 0.0, 0.999),
      std::min(std::hypot(dx, dy) / o_.max_length, 0.999), (std::atan2(dy, dx) + M_PI) / (2.0 * M_PI + 1e-9)};
  const int b = o_.bins + 1;  // one extra tile per dimension for the offset
  const size_t per = static_cast<size_t>(b) * b * b * b;
  out->clear();
  for (int k = 0; k < o_.tilings; ++k) {
    size_t idx = 0;
    for (int d = 0; d < 4; ++d) {
      int i = static_cast<int>(std::floor(f[d] * o_.bins + offsets_[k][d]));
      if (d == 3) i %= o_.bins;  // the angle wraps around
      idx = idx * b + static_cast<size_t>(std::clamp(i, 0, b - 1));
    }
    out->push_back(k * per + idx);
  }
}

void TileCodingClassifier::train(const Tracking& t, Motion label) {
  std::vector<size_t> active;
  tiles(t, &active);
  const float inv = 1.0f / o_.tilings;
  for (size_t i : active)
    for (int c = 0; c < 3; ++c) {
      const float p = c == static_cast<int>(label) ? 1.0f : 0.0f;
      weights_[i][c] += inv * (p * inv - weights_[i][c]);  // each tile holds its 1/m share of P(c)
    }
  ++samples_;
}

std::array<double, 3> TileCodingClassifier::probabilities(const Tracking& t) const {
  std::vector<size_t> active;
  tiles(t, &active);
  std::array<double, 3> p{0, 0, 0};
  for (size_t i : active)
    for (int c = 0; c < 3; ++c) p[c] += weights_[i][c];
  return p;
}

Motion TileCodingClassifier::classify(const Tracking& t) const {
  const auto p = probabilities(t);
  return static_cast<Motion>(std::max_element(p.begin(), p.end()) - p.begin());
}

void TileCodingClassifier::save(const std::string& path) const {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  // Sparse: only tiles that training touched; the others keep the uniform prior.
  const float prior = 1.0f / (3 * o_.tilings);
  size_t touched = 0;
  for (const auto& w : weights_) touched += w[0] != prior || w[1] != prior || w[2] != prior;
  f << "rescue_slam_tile_coding 2\n"
    << width_ << " " << height_ << " " << o_.tilings << " " << o_.bins << " " << o_.max_length << " " << o_.seed << " "
    << samples_ << " " << touched << "\n";
  f.precision(5);
  for (size_t i = 0; i < weights_.size(); ++i) {
    const auto& w = weights_[i];
    if (w[0] != prior || w[1] != prior || w[2] != prior) f << i << " " << w[0] << " " << w[1] << " " << w[2] << "\n";
  }
}

TileCodingClassifier TileCodingClassifier::load(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open");
  std::string magic;
  int version = 0;
  f >> magic >> version;
  if (magic != "rescue_slam_tile_coding" || version != 2)
    throw std::runtime_error(path + ": not a tile-coding model (version 2)");
  int w = 0, h = 0;
  TileCodingOptions o;
  size_t samples = 0, touched = 0;
  f >> w >> h >> o.tilings >> o.bins >> o.max_length >> o.seed >> samples >> touched;
  if (!f || w <= 0 || h <= 0 || o.tilings <= 0 || o.tilings > 64 || o.bins <= 0 || o.bins > 32)
    throw std::runtime_error(path + ": bad header");
  TileCodingClassifier c(w, h, o);
  for (size_t k = 0; k < touched; ++k) {
    size_t i = 0;
    float a, b, d;
    if (!(f >> i >> a >> b >> d)) throw std::runtime_error(path + ": truncated weights");
    if (i >= c.weights_.size() || !std::isfinite(a) || !std::isfinite(b) || !std::isfinite(d))
      throw std::runtime_error(path + ": tile index or weight out of range");
    c.weights_[i] = {a, b, d};
  }
  c.samples_ = samples;
  return c;
}

// --- Rotation filter (Algorithm 1) --------------------------------------------------------------------------

RotationEstimate estimateRotation(const std::vector<Tracking>& all, const cv::Size& image,
                                  const RotationFilterOptions& o, std::mt19937* rng) {
  RotationEstimate r;
  std::vector<const Tracking*> t;
  for (const auto& x : all)
    if (cv::norm(x.end - x.start) >= o.min_vector_length) t.push_back(&x);
  if (t.size() < 2) return r;
  std::uniform_int_distribution<size_t> pick(0, t.size() - 1);
  std::map<std::pair<int, int>, std::vector<cv::Point2f>> bins;
  for (int s = 0; s < o.samples; ++s) {
    const Tracking& a = *t[pick(*rng)];
    const Tracking& b = *t[pick(*rng)];
    if (&a == &b) continue;
    // Perpendicular bisector of each start -> end segment: through the midpoint, along the normal.
    const cv::Point2f ma = 0.5f * (a.start + a.end), mb = 0.5f * (b.start + b.end);
    cv::Point2f da = a.end - a.start, db = b.end - b.start;
    da *= 1.0f / static_cast<float>(cv::norm(da));
    db *= 1.0f / static_cast<float>(cv::norm(db));
    const cv::Point2f na(-da.y, da.x), nb(-db.y, db.x);
    const double det = na.x * (-nb.y) - na.y * (-nb.x);
    if (std::abs(det) < o.min_determinant) continue;
    // ma + s na = mb + u nb
    const cv::Point2f w = mb - ma;
    const double sa = (w.x * (-nb.y) - w.y * (-nb.x)) / det;
    const cv::Point2f c = ma + static_cast<float>(sa) * na;
    if (c.x < 0 || c.y < 0 || c.x >= image.width || c.y >= image.height) continue;  // far centre: no rotation
    bins[{static_cast<int>(c.x / o.bin_size), static_cast<int>(c.y / o.bin_size)}].push_back(c);
    ++r.centres;
  }
  if (r.centres < o.min_centres) return r;
  const auto peak = std::max_element(bins.begin(), bins.end(),
                                     [](const auto& x, const auto& y) { return x.second.size() < y.second.size(); });
  cv::Point2f centre(0, 0);
  for (const auto& p : peak->second) centre += p;
  centre *= 1.0f / peak->second.size();
  double sum = 0.0;
  int n = 0;
  for (const Tracking* x : t) {
    const cv::Point2f vi = x->start - centre, vj = x->end - centre;
    const double ni = cv::norm(vi), nj = cv::norm(vj);
    if (ni < 1.0 || nj < 1.0) continue;
    sum += std::asin(std::clamp((vi.x * vj.y - vi.y * vj.x) / (ni * nj), -1.0, 1.0));
    ++n;
  }
  if (n == 0) return r;
  r.valid = true;
  r.centre = centre;
  r.angle = sum / n;
  return r;
}

void derotate(const RotationEstimate& r, std::vector<Tracking>* trackings) {
  if (!r.valid) return;
  const double c = std::cos(-r.angle), s = std::sin(-r.angle);
  for (auto& t : *trackings) {
    const cv::Point2f v = t.end - r.centre;
    t.end = r.centre + cv::Point2f(static_cast<float>(c * v.x - s * v.y), static_cast<float>(s * v.x + c * v.y));
  }
}

// --- VisualOdometry -------------------------------------------------------------------------------------------

VisualOdometry::VisualOdometry(const TileCodingClassifier& classifier, const VisualOdometryOptions& options)
    : classifier_(classifier), o_(options) {}

VisualOdometryFrame VisualOdometry::update(const cv::Mat& grey, double stamp, double speed, double yaw) {
  VisualOdometryFrame out;
  const bool first = previous_.empty() || previous_.size() != grey.size();
  if (!first && !features_.empty()) {
    std::vector<cv::Point2f> prev, next;
    for (const auto& f : features_) prev.push_back(f.current);
    std::vector<uchar> status;
    std::vector<float> err;
    cv::calcOpticalFlowPyrLK(previous_, grey, prev, next, status, err, cv::Size(o_.lk_window, o_.lk_window),
                             o_.lk_levels);
    std::vector<Feature> kept;
    for (size_t i = 0; i < features_.size(); ++i) {
      if (!status[i] || err[i] > o_.max_lk_error || next[i].x < 0 || next[i].y < 0 || next[i].x >= grey.cols ||
          next[i].y >= grey.rows)
        continue;
      Feature f = features_[i];
      f.current = next[i];
      ++f.frames;
      kept.push_back(f);
    }
    features_.swap(kept);
  } else {
    features_.clear();
  }
  // Multi-frame trackings: each feature's vector since it was first seen, weighted by its age (thesis 3.4.1).
  last_.clear();
  for (const auto& f : features_)
    if (f.frames > 0) last_.push_back(Tracking{f.start, f.current, f.frames});
  out.trackings = static_cast<int>(last_.size());
  if (o_.rotation_filter) {
    out.rotation = estimateRotation(last_, grey.size(), o_.rotation, &rng_);
    derotate(out.rotation, &last_);
  }
  for (const auto& t : last_) out.votes[static_cast<int>(classifier_.classify(t))] += t.frames;
  if (!last_.empty())
    out.motion = static_cast<Motion>(std::max_element(out.votes.begin(), out.votes.end()) - out.votes.begin());

  // Restart old trackings from where they are, and top up the features.
  for (auto& f : features_)
    if (f.frames >= o_.max_track_frames) f.start = f.current, f.frames = 0;
  if (static_cast<int>(features_.size()) < o_.min_features) {
    cv::Mat mask(grey.size(), CV_8U, cv::Scalar(255));
    for (const auto& f : features_)
      cv::circle(mask, f.current, static_cast<int>(o_.feature_min_distance), cv::Scalar(0), -1);
    std::vector<cv::Point2f> corners;
    cv::goodFeaturesToTrack(grey, corners, o_.max_features - static_cast<int>(features_.size()), o_.feature_quality,
                            o_.feature_min_distance, mask);
    for (const auto& c : corners) features_.push_back(Feature{c, c, 0});
  }
  grey.copyTo(previous_);

  // Eqs 3.16, 3.17: distance from the commanded speed in the voted direction; heading from the IMU.
  const double dt = first ? 0.0 : std::max(0.0, stamp - last_stamp_);
  last_stamp_ = stamp;
  out.d = out.motion == Motion::FORWARD ? speed * dt : out.motion == Motion::BACKWARD ? -speed * dt : 0.0;
  out.alpha = 0.0;
  if (std::isfinite(yaw)) {
    if (have_yaw_) out.alpha = wrapAngle(yaw - last_yaw_);
    have_yaw_ = true;
    last_yaw_ = yaw;
  }
  Eigen::Matrix2d cov = motionCovariance(out.d, out.alpha, o_.noise);
  cov(0, 0) = std::abs(out.d) * o_.sigma_d * o_.sigma_d;
  filter_.predict(out.d, out.alpha, cov);
  out.pose = filter_.pose();
  return out;
}

}  // namespace rescue_slam
