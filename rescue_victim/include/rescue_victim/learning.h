// Learning the MRF (thesis 7.3.2, SPEC.md 6.5): maximum-margin weights by a 1-slack cutting-plane structural SVM
// with loss-augmented MAP (exact, by min-cut) and w_e >= 0; the area-based score; 3-fold cross-validation; the
// genetic model selection over edge types; the SVM baseline of 6.6 (OpenCV ml). ROS-free.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "rescue_victim/mrf.h"

namespace rescue_victim {

// Image sets of Table 7.2.
enum ImageSet : int { SET_HUMAN = 0, SET_FAKED = 1, SET_BOTH = 2, SET_EMPTY = 3 };
const char* imageSetName(int set);
int imageSetFromName(const std::string& name);  // -1 if unknown

// One labelled colour/thermal pair: its evidence frames and the truth per frame (1 = on a human body).
struct LabelledImage {
  std::string scene;
  int fold = 0;
  int set = SET_EMPTY;
  int width = 320, height = 240;  // colour image
  std::vector<Evidence> frames;
  std::vector<int> labels;
  std::string color_path, thermal_path;  // the labelled frame's images (data sets on disk)
  bool hasHuman() const { return set == SET_HUMAN || set == SET_BOTH; }
};

struct TrainOptions {
  double C = 5000.0;  // weight of the slack (the mean loss per image) against ||w||^2 / 2 (3-fold CV: 50 -> 84 %, 500
                      // -> 88 %, 5000 -> 90 %, 50000 -> 88 % of frames)
  int max_iterations = 150;          // cutting planes
  double epsilon = 0.01;             // stop when no constraint is violated by more than this (loss per image)
  double false_negative_loss = 1.0;  // Hamming loss of a missed victim frame
  double false_positive_loss = 1.0;  // and of a false alarm
};
struct TrainReport {
  int iterations = 0;
  double slack = 0.0;
  bool converged = false;
};
// Joint feature map Psi(x, y), laid out as MrfWeights::flat().
Eigen::VectorXd jointFeatures(const MrfGraph& graph, const std::vector<int>& labels, int edge_features);
MrfWeights trainMaxMargin(const std::vector<MrfGraph>& graphs, const std::vector<std::vector<int>>& labels,
                          int edge_features, const TrainOptions& options, TrainReport* report = nullptr);

// The area-based metric (SPEC.md 6.5): the share of the evidence-covered image area (union of all frames' colour
// boxes) where the prediction (union of frames classified victim) equals the truth (union of the human frames).
struct AreaCount {
  double correct = 0.0, total = 0.0;
  double pct() const { return total > 0 ? 100.0 * correct / total : 100.0; }
};
AreaCount areaAccuracy(const LabelledImage& image, const std::vector<int>& predicted);

struct CvResult {
  std::vector<std::vector<int>> predictions;  // per image, from the fold that held it out
  double area_accuracy_pct = 0.0;
  double frame_accuracy_pct = 0.0;
  double inference_ms = 0.0;  // mean per image: graph, potentials and MAP
  uint32_t active = 0;
};
// k-fold cross-validation by the images' folds: trains on the other folds, predicts the held-out one.
CvResult crossValidate(const std::vector<LabelledImage>& data, const EdgeVocabulary& vocabulary, uint32_t active,
                       const MrfOptions& mrf, const TrainOptions& train, MapSolver solver, int folds = 3);
// Trains on every image (the model shipped).
MrfModel trainModel(const std::vector<LabelledImage>& data, const EdgeVocabulary& vocabulary, uint32_t active,
                    const MrfOptions& mrf, const TrainOptions& train, TrainReport* report = nullptr);
// Labels of one image under a model.
std::vector<int> classify(const MrfModel& model, const LabelledImage& image, MapSolver solver);

// S = U - alpha C (eq 7.4, [A33]): U in %, C the mean inference time in ms.
inline double modelScore(double accuracy_pct, double inference_ms, double alpha = 2.0) {
  return accuracy_pct - alpha * inference_ms;
}

struct GaOptions {
  int bits = 9;                // one per edge type
  int population = 10;         // thesis
  double mutation = 0.0;       // per bit; 0 = 1 / bits (thesis)
  int max_evaluations = 100;   // unique models trained (SPEC suggestion)
  int patience = 10;           // generations without improvement
  int max_generations = 1000;  // a guard when children repeat evaluated models only
  uint64_t seed = 1;
  std::function<bool(uint32_t)> stop_when;  // optional: stop once this model has been evaluated
};
struct GaResult {
  uint32_t best = 0;
  double best_score = -1e300;
  int evaluations = 0;          // unique models evaluated
  int evaluations_to_best = 0;  // unique evaluations when the best was first evaluated
  int generations = 0;
  std::vector<uint32_t> order;  // models in the order they were first evaluated
};
// Elitism, tournament selection of parents, one-point crossover, uniform mutation, and a memo of evaluated bit
// strings so that no model is trained twice. score(mask) is called once per unique mask.
GaResult geneticSelect(const std::function<double(uint32_t)>& score, const GaOptions& options);

// The SVM baseline (SPEC.md 6.6): an RBF SVM on the node features alone (standardised), OpenCV ml.
class SvmBaseline {
 public:
  SvmBaseline();
  ~SvmBaseline();
  bool train(const std::vector<LabelledImage>& data, const std::vector<int>& image_indices);
  std::vector<int> predict(const LabelledImage& image) const;

 private:
  struct Impl;
  Impl* impl_;
};

// A labelled data set on disk (layout in rescue_victim/README.md): scenes.csv and one directory per scene with the
// colour/thermal sequence, the truth masks and the scan. Evidence is extracted with the given options (the face
// cascade must be set) and each frame labelled by the share of its box on a human body. false + *error if the
// directory is not a data set.
struct DatasetOptions {
  ExtractorOptions extractor;
  double positive_overlap = 0.3;  // share of a frame's box on a human body for a positive label
};
bool loadDataset(const std::string& dir, const DatasetOptions& options, std::vector<LabelledImage>* out,
                 std::string* error);

}  // namespace rescue_victim
