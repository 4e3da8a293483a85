// Associative Markov network over evidence frames (thesis 7.3.1, SPEC.md 6.3-6.4): one node per frame, edges to the
// 4 nearest frames within 60 cm whose edge type the model activates, log-linear potentials, MAP by the LP
// relaxation (GLPK) or by an exact s-t minimum cut (Boost's Boykov-Kolmogorov max-flow; K = 2, associative).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "rescue_victim/evidence.h"

namespace rescue_victim {

// Maps each unordered pair of evidence types to an edge type (a "concept", thesis Table 7.1; [A32]: 9 by default).
struct EdgeVocabulary {
  struct Concept {
    std::string name;
    std::vector<std::array<int, 2>> pairs;  // evidence types
  };
  std::vector<Concept> concepts;
  int conceptOf(int type_a, int type_b) const;  // -1 if no concept covers the pair
  int find(const std::string& name) const;      // -1 if unknown
  size_t size() const { return concepts.size(); }
  // The 9 default concepts of SPEC.md 6.3: heat-skin, heat-motion, heat-face, motion-face, motion-skin, skin-face,
  // same-heat-skin, same-motion, same-face (motion and face of either camera).
  static EdgeVocabulary defaults();
};

struct MrfOptions {
  int neighbours = 4;         // nearest frames a node connects to (thesis)
  double max_distance = 0.6;  // m, real-world distance of connected frames (thesis)
};

// Node features per evidence type (the unary is type-specific: a warm box means something else than a skin-coloured
// one): bias, sqrt(area share), fill, range / 4 m, unplaced, width and height in m, mean value / 255, and the
// squares of the last three (a linear unary can then prefer a band: body temperature, not a radiator's; a head's
// size, not a wall's); laid out in the block of the node's type, the other blocks zero.
constexpr int kFeaturesPerType = 11;
constexpr int kNodeFeatures = kEvidenceTypes * kFeaturesPerType;
inline int edgeFeatureCount(const EdgeVocabulary& v) { return static_cast<int>(v.size()) + 1; }  // one-hot, proximity

struct MrfNode {
  int type = 0;
  bool placed = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::VectorXd x;  // kNodeFeatures
};
struct MrfEdge {
  int i = 0, j = 0, concept = 0;
  Eigen::VectorXd x;  // edgeFeatureCount
};
struct MrfGraph {
  std::vector<MrfNode> nodes;
  std::vector<MrfEdge> edges;
};

Eigen::VectorXd nodeFeatures(const Evidence& e, int image_width, int image_height);

// active: bit c set = concept c activated. Frames that could not be placed get no edges (their unary alone decides).
MrfGraph buildGraph(const std::vector<Evidence>& frames, int image_width, int image_height,
                    const EdgeVocabulary& vocabulary, uint32_t active, const MrfOptions& options = MrfOptions());

// w_n^k (2 x kNodeFeatures), w_e^k (2 x edge features); class 1 = victim.
struct MrfWeights {
  Eigen::MatrixXd node, edge;
  static MrfWeights zero(int edge_features);
  Eigen::VectorXd flat() const;  // node row 0, row 1, edge row 0, row 1
  static MrfWeights fromFlat(const Eigen::VectorXd& w, int edge_features);
};

// Log potentials: unary[i][k] = w_n^k . x_i, pairwise[e][k] = w_e^k . x_e (reward when both ends take class k).
struct Potentials {
  std::vector<std::array<double, 2>> unary, pairwise;
};
Potentials potentials(const MrfGraph& graph, const MrfWeights& weights);
double mapScore(const MrfGraph& graph, const Potentials& p, const std::vector<int>& labels);

// Exact MAP of a binary associative model (every pairwise reward >= 0) by minimum cut. Negative rewards are
// clamped to 0 (they break associativity; learning keeps w_e >= 0).
std::vector<int> mapMinCut(const MrfGraph& graph, const Potentials& p);
// MAP by the LP relaxation (eqs 7.2-7.3) solved by GLPK's simplex; labels from y_i^1 > 1/2. *objective (optional):
// the LP optimum. Returns an empty vector if GLPK fails (with the reason in *error).
std::vector<int> mapLp(const MrfGraph& graph, const Potentials& p, double* objective = nullptr,
                       std::string* error = nullptr);

enum class MapSolver { MINCUT, LP };
bool mapSolverFromName(const std::string& name, MapSolver* out);

// A detector model: vocabulary, active concepts, graph options and weights (the YAML file in config/).
struct MrfModel {
  EdgeVocabulary vocabulary = EdgeVocabulary::defaults();
  uint32_t active = 0;
  MrfOptions options;
  MrfWeights weights = MrfWeights::zero(edgeFeatureCount(EdgeVocabulary::defaults()));
  std::string note;  // provenance (how it was selected and trained)
};
// Parses a model; false with a clear message for a file that does not parse, names an unknown evidence or edge type,
// or has weights of the wrong size.
bool modelFromYaml(const std::string& text, MrfModel* out, std::string* error);
bool loadModel(const std::string& path, MrfModel* out, std::string* error);
std::string modelToYaml(const MrfModel& model);
std::string activeNames(const EdgeVocabulary& vocabulary, uint32_t active);  // "heat-skin+heat-face" or "none"

// Per-node victim probability: the max-marginal difference of the MAP through a logistic, computed exactly by one
// extra min-cut per node with the node clamped to the other class.
std::vector<double> nodeConfidence(const MrfGraph& graph, const Potentials& p, const std::vector<int>& labels);

}  // namespace rescue_victim
