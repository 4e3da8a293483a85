#include "rescue_slam/slip_classifier.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace rescue_slam {

std::array<double, 4> wheelSpeedDifferences(const std::array<double, 4>& v) {
  return {v[0] - v[2], v[1] - v[3], v[0] - v[1], v[2] - v[3]};
}

std::array<double, 8> slipFeatures(const std::array<double, 4>& v) {
  const auto d = wheelSpeedDifferences(v);
  const double scale = std::max(std::abs(0.25 * (v[0] + v[1] + v[2] + v[3])), 0.05);
  std::array<double, 8> f{};
  for (int i = 0; i < 4; ++i) {
    f[i] = std::abs(d[i]);
    f[4 + i] = std::abs(d[i]) / scale;
  }
  return f;
}

DecisionTree::DecisionTree(std::vector<Node> nodes, int feature_count)
    : nodes_(std::move(nodes)), feature_count_(feature_count) {
  // Children must point forward (sklearn's order), which also rules out cycles.
  for (size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    if (n.feature < 0) continue;
    if (n.feature >= feature_count_)
      throw std::runtime_error("node " + std::to_string(i) + ": feature index out of range");
    for (int c : {n.left, n.right})
      if (c <= static_cast<int>(i) || c >= static_cast<int>(nodes_.size()))
        throw std::runtime_error("node " + std::to_string(i) + ": child index out of range");
  }
}

DecisionTree DecisionTree::loadYaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const std::exception& e) { throw std::runtime_error(path + ": " + e.what()); }
  if (!root["nodes"] || !root["nodes"].IsSequence() || root["nodes"].size() == 0)
    throw std::runtime_error(path + ": no 'nodes' list");
  const int features =
      root["features"] && root["features"].IsSequence() ? static_cast<int>(root["features"].size()) : 8;
  std::vector<Node> nodes;
  for (const auto& n : root["nodes"]) {
    if (!n.IsSequence() || n.size() != 5)
      throw std::runtime_error(path + ": a node is not [feature, threshold, left, right, class]");
    Node x;
    x.feature = n[0].as<int>();
    x.threshold = n[1].as<double>();
    x.left = n[2].as<int>();
    x.right = n[3].as<int>();
    x.label = n[4].as<int>();
    nodes.push_back(x);
  }
  try {
    return DecisionTree(std::move(nodes), features);
  } catch (const std::exception& e) { throw std::runtime_error(path + ": " + e.what()); }
}

int DecisionTree::classify(const double* f) const {
  if (nodes_.empty()) return 0;
  int i = 0;
  while (nodes_[i].feature >= 0) i = f[nodes_[i].feature] <= nodes_[i].threshold ? nodes_[i].left : nodes_[i].right;
  return nodes_[i].label;
}

SlipClassifier::SlipClassifier(DecisionTree tree, const SlipClassifierOptions& options)
    : tree_(std::move(tree)), o_(options) {}

void SlipClassifier::reset() {
  speeds_.clear();
  votes_.clear();
  raw_ = false;
}

bool SlipClassifier::update(const std::array<double, 4>& v) {
  for (double x : v)
    if (!std::isfinite(x))
      return votes_.empty() ? false : std::count(votes_.begin(), votes_.end(), true) >= o_.vote_needed;
  speeds_.push_back(v);
  while (static_cast<int>(speeds_.size()) > std::max(1, o_.speed_window)) speeds_.pop_front();
  mean_.fill(0.0);
  for (const auto& s : speeds_)
    for (int w = 0; w < 4; ++w) mean_[w] += s[w] / speeds_.size();
  const auto f = slipFeatures(mean_);
  raw_ = tree_.classify(f.data()) == 1;
  votes_.push_back(raw_);
  while (static_cast<int>(votes_.size()) > std::max(1, o_.vote_window)) votes_.pop_front();
  return std::count(votes_.begin(), votes_.end(), true) >= o_.vote_needed;
}

}  // namespace rescue_slam
