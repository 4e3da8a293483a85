// Slip detection of the 4WD Zerg (thesis 3.3, SPEC 3.2): a decision tree over the differences of the four wheel
// speeds, trained offline (scripts/train_slip_classifier.py) and loaded from YAML, with a moving average of the wheel
// speeds in front of it and a k-of-n majority filter behind it against chattering. ROS-free (yaml-cpp for the model).
#pragma once

#include <array>
#include <deque>
#include <string>
#include <vector>

namespace rescue_slam {

// The features of train_slip_classifier.py, in its order: |dv_left|, |dv_right|, |dv_front|, |dv_rear| (m/s) and
// the same divided by max(|mean v|, 0.05 m/s); dv_left = v_LF - v_LR, dv_right = v_RF - v_RR,
// dv_front = v_LF - v_RF, dv_rear = v_LR - v_RR. Wheel order LF, RF, LR, RR.
std::array<double, 8> slipFeatures(const std::array<double, 4>& wheel_speed);
// The signed differences themselves (rescue_msgs/SlipState order: left, right, front, rear).
std::array<double, 4> wheelSpeedDifferences(const std::array<double, 4>& wheel_speed);

class DecisionTree {
 public:
  struct Node {
    int feature = -1;        // -1: leaf
    double threshold = 0.0;  // go left if feature <= threshold
    int left = -1, right = -1;
    int label = 0;  // class of a leaf (0 = normal, 1 = slip)
  };
  // Throws std::runtime_error naming the file and the problem (missing keys, child out of range, cycles).
  static DecisionTree loadYaml(const std::string& path);
  explicit DecisionTree(std::vector<Node> nodes = {}, int feature_count = 8);
  int classify(const double* features) const;
  bool empty() const { return nodes_.empty(); }
  size_t size() const { return nodes_.size(); }

 private:
  std::vector<Node> nodes_;
  int feature_count_ = 8;
};

struct SlipClassifierOptions {
  int speed_window = 5;  // encoder samples averaged before the features (250 ms at 20 Hz)
  int vote_window = 5;   // majority filter: slip if at least vote_needed of the last vote_window samples say so
  int vote_needed = 3;
};

class SlipClassifier {
 public:
  SlipClassifier(DecisionTree tree, const SlipClassifierOptions& options = SlipClassifierOptions());
  // One encoder sample's wheel speeds (m/s); returns the filtered decision.
  bool update(const std::array<double, 4>& wheel_speed);
  bool rawDecision() const { return raw_; }
  const std::array<double, 4>& averagedSpeeds() const { return mean_; }
  void reset();

 private:
  DecisionTree tree_;
  SlipClassifierOptions o_;
  std::deque<std::array<double, 4>> speeds_;
  std::deque<bool> votes_;
  std::array<double, 4> mean_{};
  bool raw_ = false;
};

}  // namespace rescue_slam
