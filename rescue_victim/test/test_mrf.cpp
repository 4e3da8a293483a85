#include <gtest/gtest.h>

#include <random>

#include "rescue_victim/mrf.h"

using namespace rescue_victim;

namespace {
Evidence frame(int type, double x, double y, double z) {
  Evidence e;
  e.type = type;
  e.box = e.box_color = cv::Rect(10, 10, 20, 20);
  e.pixels = 300;
  e.center = Eigen::Vector3d(x, y, z);
  e.range = e.center.norm();
  return e;
}

// A random model: random unaries, random non-negative pairwise rewards on a random graph.
void randomModel(std::mt19937& rng, int n, MrfGraph* g, Potentials* p) {
  std::uniform_real_distribution<double> u(-2, 2), r(0, 2);
  g->nodes.assign(n, MrfNode());
  p->unary.resize(n);
  for (int i = 0; i < n; ++i) p->unary[i] = {u(rng), u(rng)};
  g->edges.clear();
  p->pairwise.clear();
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (r(rng) < 0.8) {
        MrfEdge e;
        e.i = i, e.j = j;
        g->edges.push_back(e);
        p->pairwise.push_back({r(rng), r(rng)});
      }
}

double bruteForce(const MrfGraph& g, const Potentials& p) {
  const int n = static_cast<int>(g.nodes.size());
  double best = -1e300;
  for (int mask = 0; mask < (1 << n); ++mask) {
    std::vector<int> y(n);
    for (int i = 0; i < n; ++i) y[i] = mask >> i & 1;
    best = std::max(best, mapScore(g, p, y));
  }
  return best;
}
}  // namespace

TEST(Vocabulary, NineDefaultConceptsCoverEveryPair) {
  const EdgeVocabulary v = EdgeVocabulary::defaults();
  EXPECT_EQ(v.size(), 9u);
  for (int a = 0; a < kEvidenceTypes; ++a)
    for (int b = 0; b < kEvidenceTypes; ++b) EXPECT_GE(v.conceptOf(a, b), 0) << a << " " << b;
  EXPECT_EQ(v.conceptOf(IR_HEAT, COLOR_SKIN), v.find("heat-skin"));
  EXPECT_EQ(v.conceptOf(COLOR_SKIN, IR_HEAT), v.find("heat-skin"));
  EXPECT_EQ(v.conceptOf(IR_MOTION, COLOR_FACE), v.find("motion-face"));
  EXPECT_EQ(v.conceptOf(COLOR_MOTION, IR_MOTION), v.find("same-motion"));
  EXPECT_EQ(v.find("nonsense"), -1);
}

TEST(Graph, FourNearestWithinSixtyCentimetresOfActiveTypes) {
  const EdgeVocabulary v = EdgeVocabulary::defaults();
  std::vector<Evidence> f;
  f.push_back(frame(IR_HEAT, 0, 0, 2));
  for (int k = 1; k <= 5; ++k) f.push_back(frame(COLOR_SKIN, 0.1 * k, 0, 2));  // 0.1 .. 0.5 m away
  f.push_back(frame(COLOR_SKIN, 0.9, 0, 2));                                   // too far from the heat frame
  Evidence unplaced = frame(COLOR_FACE, 0, 0, 2);
  unplaced.center = Eigen::Vector3d::Constant(NAN);
  f.push_back(unplaced);
  const uint32_t heat_skin = 1u << v.find("heat-skin");
  MrfGraph g = buildGraph(f, 320, 240, v, heat_skin);
  ASSERT_EQ(g.nodes.size(), 8u);
  EXPECT_FALSE(g.nodes[7].placed);
  EXPECT_EQ(g.nodes[7].x[COLOR_FACE * kFeaturesPerType + 4], 1.0);  // the "unplaced" feature of its type
  EXPECT_EQ(g.nodes[7].x.sum(), g.nodes[7].x.segment(COLOR_FACE * kFeaturesPerType, kFeaturesPerType).sum());
  // The heat frame reaches its 4 nearest skin frames (0.1 .. 0.4 m); the skin-skin edges are not active.
  int heat_edges = 0;
  for (const MrfEdge& e : g.edges) {
    EXPECT_EQ(e.concept, v.find("heat-skin"));
    EXPECT_NE(e.j, 7);
    if (e.i == 0) {
      ++heat_edges;
      EXPECT_LE(e.j, 5);
    }
    EXPECT_GE(e.x[v.size()], 0.0);
    EXPECT_LE(e.x[v.size()], 1.0);
  }
  // Skin frame 5 has four skin frames nearer than the heat frame (0.5 m), so it adds no heat edge.
  EXPECT_EQ(heat_edges, 4);
  EXPECT_TRUE(buildGraph(f, 320, 240, v, 0).edges.empty());
  EXPECT_FALSE(buildGraph(f, 320, 240, v, (1u << v.size()) - 1).edges.empty());
}

TEST(Map, MinCutIsExactAgainstBruteForce) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    MrfGraph g;
    Potentials p;
    randomModel(rng, 1 + trial % 10, &g, &p);
    const std::vector<int> y = mapMinCut(g, p);
    EXPECT_NEAR(mapScore(g, p, y), bruteForce(g, p), 1e-9) << trial;
  }
}

TEST(Map, LpRelaxationAgreesWithMinCutOnRandomModels) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    MrfGraph g;
    Potentials p;
    randomModel(rng, 2 + trial % 30, &g, &p);
    double objective = 0;
    std::string error;
    const std::vector<int> lp = mapLp(g, p, &objective, &error);
    ASSERT_EQ(lp.size(), g.nodes.size()) << error;
    const std::vector<int> mc = mapMinCut(g, p);
    // Associative binary models have an integral LP: same optimum value, and the rounded labels reach it.
    EXPECT_NEAR(objective, mapScore(g, p, mc), 1e-6) << trial;
    EXPECT_NEAR(mapScore(g, p, lp), mapScore(g, p, mc), 1e-6) << trial;
  }
}

TEST(Map, EmptyAndSingleNodeGraphs) {
  MrfGraph g;
  Potentials p;
  EXPECT_TRUE(mapMinCut(g, p).empty());
  EXPECT_TRUE(mapLp(g, p).empty());
  g.nodes.resize(1);
  p.unary = {{0.5, 1.5}};
  EXPECT_EQ(mapMinCut(g, p), std::vector<int>{1});
  EXPECT_EQ(mapLp(g, p), std::vector<int>{1});
  p.unary = {{2.0, -1.0}};
  EXPECT_EQ(mapMinCut(g, p), std::vector<int>{0});
  const std::vector<double> c = nodeConfidence(g, p, {0});
  EXPECT_NEAR(c[0], 1.0 / (1.0 + std::exp(3.0)), 1e-9);  // margin 3 for "not victim"
}

TEST(Map, AssociativeEdgePullsAWeakNodeAlong) {
  // Node 0 is clearly a victim, node 1 slightly not; a strong victim-victim reward flips node 1.
  MrfGraph g;
  g.nodes.resize(2);
  MrfEdge e;
  e.i = 0, e.j = 1;
  g.edges.push_back(e);
  Potentials p;
  p.unary = {{0.0, 3.0}, {0.5, 0.0}};
  p.pairwise = {{0.0, 0.0}};
  EXPECT_EQ(mapMinCut(g, p), (std::vector<int>{1, 0}));
  p.pairwise = {{0.0, 1.0}};
  EXPECT_EQ(mapMinCut(g, p), (std::vector<int>{1, 1}));
  EXPECT_EQ(mapLp(g, p), (std::vector<int>{1, 1}));
}

TEST(Model, YamlRoundTripAndClearErrors) {
  MrfModel m;
  m.active = (1u << 0) | (1u << 2);
  m.weights.node.setRandom();
  m.weights.edge = m.weights.edge.setRandom().cwiseAbs();
  m.note = "test";
  MrfModel back;
  std::string error;
  ASSERT_TRUE(modelFromYaml(modelToYaml(m), &back, &error)) << error;
  EXPECT_EQ(back.active, m.active);
  EXPECT_EQ(back.vocabulary.size(), 9u);
  EXPECT_LT((back.weights.node - m.weights.node).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT((back.weights.edge - m.weights.edge).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_EQ(activeNames(back.vocabulary, back.active), "heat-skin+heat-face");

  EXPECT_FALSE(modelFromYaml("node_weights: [1, 2", &back, &error));
  EXPECT_NE(error.find("does not parse"), std::string::npos);
  std::string text = modelToYaml(m);
  std::string bad = text;
  bad.replace(bad.find("active_edge_types: [heat-skin"), 30, "active_edge_types: [warm-fuzzy");
  EXPECT_FALSE(modelFromYaml(bad, &back, &error));
  EXPECT_NE(error.find("unknown edge type warm-fuzzy"), std::string::npos) << error;
  bad = text;
  bad.replace(bad.find("IR_HEAT"), 7, "IR_SMELL");
  EXPECT_FALSE(modelFromYaml(bad, &back, &error));
  EXPECT_NE(error.find("unknown evidence type IR_SMELL"), std::string::npos) << error;
  EXPECT_FALSE(
      modelFromYaml("active_edge_types: []\nnode_weights: [[1], [2]]\nedge_weights: [[], []]\n", &back, &error));
  EXPECT_NE(error.find("node_weights row 0 needs 66 values"), std::string::npos) << error;
  EXPECT_FALSE(loadModel("/nonexistent.yaml", &back, &error));
  EXPECT_NE(error.find("cannot open"), std::string::npos);
}
