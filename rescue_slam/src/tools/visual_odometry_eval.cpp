// Trains and evaluates the Lurker's visual odometry on vo_dataset sequences (rescue_sim): PGM frames + frames.csv.
//   visual_odometry_eval --train DIR [DIR...] --model OUT.model
//   visual_odometry_eval --eval DIR --model MODEL [--no-rotation-filter] [--max-track-frames N]
// Training labels each multi-frame tracking with the motion of its frame (thesis 3.4: automatic labels from mild
// tele-operation, checked frame by frame; here the simulator's speed does the checking). Evaluation prints one JSON
// line: frames, per-vector and per-frame (voted) classification accuracy, distance travelled by truth and by VO,
// relative distance error (cm per m) overall and over 2 m segments (mean and std), and frames per second of the VO
// itself (image loading excluded).
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "rescue_slam/visual_odometry.h"

namespace {
struct Frame {
  std::string file;
  double t, truth_v, distance, imu_yaw, speed;
  int command;
};

std::vector<Frame> readFrames(const std::string& dir) {
  std::ifstream f(dir + "/frames.csv");
  if (!f) throw std::runtime_error("cannot open " + dir + "/frames.csv");
  std::string line;
  std::getline(f, line);
  std::vector<Frame> out;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::vector<std::string> c;
    std::string x;
    while (std::getline(ss, x, ',')) c.push_back(x);
    if (c.size() < 13) continue;
    out.push_back(Frame{dir + "/" + c[1], std::stod(c[2]), std::stod(c[4]), std::stod(c[10]), std::stod(c[11]),
                        std::stod(c[12]), std::stoi(c[3])});
  }
  return out;
}

// The motion the frame shows: the drive command, corrected by what the robot really did (it takes a quarter second
// to reach or leave its speed), as the thesis's labels were checked frame by frame.
rescue_slam::Motion label(const Frame& f) {
  return f.truth_v > 0.05    ? rescue_slam::Motion::FORWARD
         : f.truth_v < -0.05 ? rescue_slam::Motion::BACKWARD
                             : rescue_slam::Motion::NONE;
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> train_dirs;
  std::string eval_dir, model;
  bool rotation_filter = true;
  int max_track_frames = rescue_slam::VisualOdometryOptions().max_track_frames;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--train") {
      while (i + 1 < argc && argv[i + 1][0] != '-') train_dirs.push_back(argv[++i]);
    } else if (k == "--eval" && i + 1 < argc)
      eval_dir = argv[++i];
    else if (k == "--model" && i + 1 < argc)
      model = argv[++i];
    else if (k == "--no-rotation-filter")
      rotation_filter = false;
    else if (k == "--max-track-frames" && i + 1 < argc)
      max_track_frames = std::atoi(argv[++i]);
    else {
      std::cerr << "usage: visual_odometry_eval (--train DIR... | --eval DIR) --model MODEL [--no-rotation-filter]\n";
      return 2;
    }
  }
  if (model.empty() || (train_dirs.empty() == eval_dir.empty())) {
    std::cerr << "visual_odometry_eval: give --model and either --train DIR... or --eval DIR\n";
    return 2;
  }
  try {
    rescue_slam::VisualOdometryOptions o;
    o.rotation_filter = rotation_filter;
    o.max_track_frames = max_track_frames;
    if (!train_dirs.empty()) {
      rescue_slam::TileCodingClassifier classifier;
      for (const auto& dir : train_dirs) {
        rescue_slam::VisualOdometry vo(classifier, o);
        for (const Frame& f : readFrames(dir)) {
          const cv::Mat img = cv::imread(f.file, cv::IMREAD_GRAYSCALE);
          if (img.empty()) continue;
          vo.update(img, f.t, f.speed, f.imu_yaw);
          for (const auto& t : vo.trackings()) classifier.train(t, label(f));
        }
      }
      classifier.save(model);
      std::cout << "{\"trained_trackings\": " << classifier.trainedSamples() << ", \"model\": \"" << model << "\"}"
                << std::endl;
      return 0;
    }
    const auto classifier = rescue_slam::TileCodingClassifier::load(model);
    rescue_slam::VisualOdometry vo(classifier, o);
    const auto frames = readFrames(eval_dir);
    size_t vec_ok = 0, vec_n = 0, frame_ok = 0, frame_n = 0;
    double vo_dist = 0.0, truth_dist = 0.0, secs = 0.0, seg_truth = 0.0, seg_vo = 0.0, last_t = NAN;
    std::vector<double> seg_err;
    for (const Frame& f : frames) {
      const cv::Mat img = cv::imread(f.file, cv::IMREAD_GRAYSCALE);
      if (img.empty()) continue;
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = vo.update(img, f.t, f.speed, f.imu_yaw);
      secs += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (const auto& t : vo.trackings()) vec_ok += classifier.classify(t) == label(f), ++vec_n;
      if (r.trackings > 0) frame_ok += r.motion == label(f), ++frame_n;
      // Signed distance along the track direction: truth from the simulator's speed, VO from eq 3.16.
      if (std::isfinite(last_t)) {
        const double dt = f.t - last_t;
        truth_dist += std::abs(f.truth_v) * dt;
        seg_truth += f.truth_v * dt;
      }
      vo_dist += std::abs(r.d);
      seg_vo += r.d;
      last_t = f.t;
      // Relative error over every 2 m of travel (thesis Table 3.2 reports cm per m with a std).
      static double seg_start = 0.0;
      if (truth_dist - seg_start >= 2.0) {
        seg_err.push_back(100.0 * std::abs(seg_vo - seg_truth) / (truth_dist - seg_start));
        seg_start = truth_dist;
        seg_vo = seg_truth = 0.0;
      }
    }
    double m = 0.0, s = 0.0;
    for (double e : seg_err) m += e / seg_err.size();
    for (double e : seg_err) s += (e - m) * (e - m) / seg_err.size();
    std::cout << "{\"frames\": " << frames.size() << ", \"vector_accuracy\": " << (vec_n ? double(vec_ok) / vec_n : 0.0)
              << ", \"frame_accuracy\": " << (frame_n ? double(frame_ok) / frame_n : 0.0)
              << ", \"truth_distance_m\": " << truth_dist << ", \"vo_distance_m\": " << vo_dist
              << ", \"segment_error_cm_per_m\": " << m << ", \"segment_error_std\": " << std::sqrt(s)
              << ", \"segments\": " << seg_err.size() << ", \"vo_fps\": " << (secs > 0 ? frames.size() / secs : 0.0)
              << ", \"rotation_filter\": " << (rotation_filter ? "true" : "false") << "}" << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "visual_odometry_eval: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
