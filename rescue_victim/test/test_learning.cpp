#include <gtest/gtest.h>

#include <random>
#include <numeric>
#include <set>

#include "rescue_victim/learning.h"

using namespace rescue_victim;

namespace {
Evidence frame(int type, double x, cv::Rect box) {
  Evidence e;
  e.type = type;
  e.box = e.box_color = box;
  e.pixels = box.area() / 2;
  e.center = Eigen::Vector3d(x, 0.0, 2.0);
  e.range = e.center.norm();
  return e;
}

// Images where heat alone cannot tell a victim from a radiator: a victim is heat with skin beside it (heat-skin
// edge), a radiator is heat alone, and skin alone (wood) is no victim either. Only the MRF's edges can separate
// them; the node features of a victim's heat and a radiator's heat are drawn from the same distribution.
std::vector<LabelledImage> heatSkinWorld(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-1.0, 1.0);
  std::uniform_int_distribution<int> size(16, 40);
  std::vector<LabelledImage> data;
  for (int k = 0; k < n; ++k) {
    LabelledImage img;
    img.fold = (k / 3) % 3;
    const int kind = k % 3;  // 0 victim, 1 radiator, 2 wood
    const double x = pos(rng);
    const int s = size(rng);
    if (kind == 0 || kind == 1) img.frames.push_back(frame(IR_HEAT, x, cv::Rect(100, 100, s, s)));
    if (kind == 0 || kind == 2) img.frames.push_back(frame(COLOR_SKIN, x + 0.1, cv::Rect(110, 105, s, s)));
    for (size_t i = 0; i < img.frames.size(); ++i) img.labels.push_back(kind == 0 ? 1 : 0);
    img.set = kind == 0 ? SET_HUMAN : SET_FAKED;
    data.push_back(img);
  }
  return data;
}
}  // namespace

TEST(Learning, JointFeaturesCountNodesAndAgreeingEdges) {
  MrfGraph g;
  g.nodes.resize(2);
  g.nodes[0].x = Eigen::VectorXd::Ones(kNodeFeatures);
  g.nodes[1].x = 2 * Eigen::VectorXd::Ones(kNodeFeatures);
  MrfEdge e;
  e.i = 0, e.j = 1, e.x = Eigen::VectorXd::Ones(3);
  g.edges.push_back(e);
  const Eigen::VectorXd a = jointFeatures(g, {1, 1}, 3), b = jointFeatures(g, {0, 1}, 3);
  EXPECT_DOUBLE_EQ(a.segment(kNodeFeatures, kNodeFeatures).sum(), 3.0 * kNodeFeatures);
  EXPECT_DOUBLE_EQ(a.segment(2 * kNodeFeatures + 3, 3).sum(), 3.0);
  EXPECT_DOUBLE_EQ(b.segment(2 * kNodeFeatures, 6).sum(), 0.0);  // disagreeing ends: no edge term
  // w . Psi is the MAP score.
  MrfWeights w = MrfWeights::zero(3);
  w.node.setRandom();
  w.edge.setConstant(0.7);
  EXPECT_NEAR(w.flat().dot(a), mapScore(g, potentials(g, w), {1, 1}), 1e-12);
}

TEST(Learning, MaxMarginLearnsWhatOnlyEdgesCanTell) {
  const std::vector<LabelledImage> data = heatSkinWorld(90, 1);
  const EdgeVocabulary v = EdgeVocabulary::defaults();
  const uint32_t heat_skin = 1u << v.find("heat-skin");
  TrainOptions t;
  const CvResult with = crossValidate(data, v, heat_skin, MrfOptions(), t, MapSolver::MINCUT);
  const CvResult without = crossValidate(data, v, 0, MrfOptions(), t, MapSolver::MINCUT);
  // With the edge every frame is right; without, heat frames of victims and radiators look alike.
  EXPECT_GT(with.frame_accuracy_pct, 99.0);
  EXPECT_LT(without.frame_accuracy_pct, 90.0);
  EXPECT_GT(with.area_accuracy_pct, without.area_accuracy_pct);
  const MrfModel m = trainModel(data, v, heat_skin, MrfOptions(), t);
  EXPECT_GE(m.weights.edge.minCoeff(), 0.0);  // associative
  EXPECT_GT(m.weights.edge(1, v.find("heat-skin")) + m.weights.edge(1, v.size()), 0.0);
  // LP and min-cut classify alike.
  const CvResult lp = crossValidate(data, v, heat_skin, MrfOptions(), t, MapSolver::LP);
  EXPECT_EQ(lp.predictions, with.predictions);
}

TEST(Learning, AreaAccuracyByHand) {
  LabelledImage img;
  img.frames.push_back(frame(IR_HEAT, 0, cv::Rect(0, 0, 40, 40)));      // 100 cells
  img.frames.push_back(frame(COLOR_SKIN, 0, cv::Rect(80, 0, 20, 20)));  // 25 cells, disjoint
  img.labels = {1, 0};
  EXPECT_DOUBLE_EQ(areaAccuracy(img, {1, 0}).pct(), 100.0);
  AreaCount a = areaAccuracy(img, {0, 0});
  EXPECT_DOUBLE_EQ(a.total, 125.0);
  EXPECT_DOUBLE_EQ(a.correct, 25.0);
  a = areaAccuracy(img, {1, 1});
  EXPECT_DOUBLE_EQ(a.correct, 100.0);
  // Overlap: the union counts once.
  img.frames[1].box_color = cv::Rect(20, 20, 40, 40);
  a = areaAccuracy(img, {1, 0});
  EXPECT_DOUBLE_EQ(a.total, 100.0 + 100.0 - 25.0);
  EXPECT_DOUBLE_EQ(a.correct, 175.0);  // truth and prediction are the union of frame 0: they agree everywhere
  a = areaAccuracy(img, {0, 1});
  EXPECT_DOUBLE_EQ(a.correct, 25.0);  // only the shared cells are victim in both
}

TEST(Genetic, FindsTheOptimumWithAMemoAndFewerEvaluationsThanExhaustive) {
  const uint32_t target = 0b101100101;
  std::set<uint32_t> seen;
  int calls = 0;
  auto score = [&](uint32_t m) {
    ++calls;
    EXPECT_TRUE(seen.insert(m).second) << "model " << m << " trained twice";
    return -static_cast<double>(__builtin_popcount(m ^ target));
  };
  std::vector<int> to_opt;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    seen.clear();
    calls = 0;
    GaOptions o;
    o.seed = seed;
    o.max_evaluations = 512;
    o.patience = 1000;
    o.stop_when = [&](uint32_t m) { return m == target; };
    const GaResult r = geneticSelect(score, o);
    EXPECT_EQ(r.best, target) << seed;
    EXPECT_EQ(r.evaluations, calls);
    EXPECT_EQ(r.order.size(), static_cast<size_t>(calls));
    to_opt.push_back(r.evaluations_to_best);
  }
  double mean = 0;
  for (int e : to_opt) mean += e / double(to_opt.size());
  EXPECT_LT(mean, 256.0);  // better than a blind half of the 512 models
}

TEST(Genetic, BudgetAndPatienceStopIt) {
  int calls = 0;
  GaOptions o;
  o.max_evaluations = 30;
  const GaResult r = geneticSelect([&](uint32_t) { return ++calls, 0.0; }, o);
  EXPECT_LE(r.evaluations, 30);
  EXPECT_EQ(calls, r.evaluations);
  EXPECT_LE(r.generations, o.patience + 1);  // a flat score never improves
}

TEST(Svm, BaselineSeparatesANodeFeature) {
  std::vector<LabelledImage> data = heatSkinWorld(60, 2);
  // Make skin frames of wood tiny and victims' skin large: separable on node features.
  for (LabelledImage& img : data)
    for (size_t i = 0; i < img.frames.size(); ++i)
      if (img.frames[i].type == COLOR_SKIN)
        img.frames[i].box_color = img.frames[i].box = img.labels[i] ? cv::Rect(0, 0, 100, 100) : cv::Rect(0, 0, 5, 5);
  std::vector<int> idx(data.size());
  std::iota(idx.begin(), idx.end(), 0);
  SvmBaseline svm;
  ASSERT_TRUE(svm.train(data, idx));
  int right = 0, total = 0;
  for (const LabelledImage& img : data) {
    const std::vector<int> y = svm.predict(img);
    for (size_t i = 0; i < y.size(); ++i)
      if (img.frames[i].type == COLOR_SKIN) right += y[i] == img.labels[i], ++total;
  }
  EXPECT_EQ(right, total);
}

TEST(Dataset, NotADatasetIsAClearError) {
  std::vector<LabelledImage> d;
  std::string error;
  DatasetOptions o;
  o.extractor.face.cascade = FACE_CASCADE;
  EXPECT_FALSE(loadDataset("/nonexistent", o, &d, &error));
  EXPECT_NE(error.find("scenes.csv"), std::string::npos);
}
