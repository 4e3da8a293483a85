#include "rescue_victim/mrf.h"

#include <glpk.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace rescue_victim {

int EdgeVocabulary::conceptOf(int a, int b) const {
  for (size_t c = 0; c < concepts.size(); ++c)
    for (const auto& p : concepts[c].pairs)
      if ((p[0] == a && p[1] == b) || (p[0] == b && p[1] == a)) return static_cast<int>(c);
  return -1;
}

int EdgeVocabulary::find(const std::string& name) const {
  for (size_t c = 0; c < concepts.size(); ++c)
    if (concepts[c].name == name) return static_cast<int>(c);
  return -1;
}

EdgeVocabulary EdgeVocabulary::defaults() {
  const std::vector<int> heat{IR_HEAT}, skin{COLOR_SKIN}, motion{IR_MOTION, COLOR_MOTION}, face{IR_FACE, COLOR_FACE};
  auto cross = [](const std::vector<int>& a, const std::vector<int>& b) {
    std::vector<std::array<int, 2>> out;
    for (int x : a)
      for (int y : b) {
        const std::array<int, 2> p{std::min(x, y), std::max(x, y)};
        if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
      }
    return out;
  };
  EdgeVocabulary v;
  v.concepts = {{"heat-skin", cross(heat, skin)},
                {"heat-motion", cross(heat, motion)},
                {"heat-face", cross(heat, face)},
                {"motion-face", cross(motion, face)},
                {"motion-skin", cross(motion, skin)},
                {"skin-face", cross(skin, face)},
                {"same-heat-skin", {{IR_HEAT, IR_HEAT}, {COLOR_SKIN, COLOR_SKIN}}},
                {"same-motion", cross(motion, motion)},
                {"same-face", cross(face, face)}};
  return v;
}

Eigen::VectorXd nodeFeatures(const Evidence& e, int image_width, int image_height) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kNodeFeatures);
  const double image_area = std::max(1, image_width * image_height);
  const cv::Rect& b = e.box_color.area() > 0 ? e.box_color : e.box;
  if (e.type < 0 || e.type >= kEvidenceTypes) return x;
  const int o = e.type * kFeaturesPerType;
  x[o + 0] = 1.0;
  x[o + 1] = std::sqrt(std::min(1.0, b.area() / image_area));
  x[o + 2] = e.box.area() > 0 ? std::min(1.0, double(e.pixels) / e.box.area()) : 0.0;
  x[o + 3] = e.placed() ? std::min(2.0, e.range / 4.0) : 0.0;
  x[o + 4] = e.placed() ? 0.0 : 1.0;
  x[o + 5] = std::min(3.0, e.width_m);
  x[o + 6] = std::min(3.0, e.height_m);
  x[o + 7] = e.mean_value / 255.0;
  for (int k = 0; k < 3; ++k) x[o + 8 + k] = x[o + 5 + k] * x[o + 5 + k];
  return x;
}

MrfGraph buildGraph(const std::vector<Evidence>& frames, int image_width, int image_height,
                    const EdgeVocabulary& vocabulary, uint32_t active, const MrfOptions& options) {
  MrfGraph g;
  g.nodes.reserve(frames.size());
  for (const Evidence& e : frames) {
    MrfNode n;
    n.type = e.type;
    n.placed = e.placed();
    if (n.placed) n.position = e.center;
    n.x = nodeFeatures(e, image_width, image_height);
    g.nodes.push_back(n);
  }
  const int nf = edgeFeatureCount(vocabulary);
  std::vector<std::pair<int, int>> added;
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    if (!g.nodes[i].placed) continue;
    std::vector<std::pair<double, int>> near;
    for (size_t j = 0; j < g.nodes.size(); ++j) {
      if (j == i || !g.nodes[j].placed) continue;
      const double d = (g.nodes[i].position - g.nodes[j].position).norm();
      if (d <= options.max_distance) near.emplace_back(d, static_cast<int>(j));
    }
    std::sort(near.begin(), near.end());
    if (static_cast<int>(near.size()) > options.neighbours) near.resize(options.neighbours);
    for (const auto& dn : near) {
      const int a = std::min<int>(i, dn.second), b = std::max<int>(i, dn.second);
      if (std::find(added.begin(), added.end(), std::make_pair(a, b)) != added.end()) continue;
      added.emplace_back(a, b);
      const int c = vocabulary.conceptOf(g.nodes[a].type, g.nodes[b].type);
      if (c < 0 || !(active >> c & 1u)) continue;  // the model does not use this edge type
      MrfEdge e;
      e.i = a, e.j = b, e.concept = c;
      e.x = Eigen::VectorXd::Zero(nf);
      e.x[c] = 1.0;
      e.x[nf - 1] = 1.0 - dn.first / std::max(1e-6, options.max_distance);
      g.edges.push_back(e);
    }
  }
  return g;
}

MrfWeights MrfWeights::zero(int edge_features) {
  return {Eigen::MatrixXd::Zero(2, kNodeFeatures), Eigen::MatrixXd::Zero(2, edge_features)};
}

Eigen::VectorXd MrfWeights::flat() const {
  Eigen::VectorXd w(node.size() + edge.size());
  w << node.row(0).transpose(), node.row(1).transpose(), edge.row(0).transpose(), edge.row(1).transpose();
  return w;
}

MrfWeights MrfWeights::fromFlat(const Eigen::VectorXd& w, int edge_features) {
  MrfWeights m = zero(edge_features);
  m.node.row(0) = w.segment(0, kNodeFeatures).transpose();
  m.node.row(1) = w.segment(kNodeFeatures, kNodeFeatures).transpose();
  m.edge.row(0) = w.segment(2 * kNodeFeatures, edge_features).transpose();
  m.edge.row(1) = w.segment(2 * kNodeFeatures + edge_features, edge_features).transpose();
  return m;
}

Potentials potentials(const MrfGraph& graph, const MrfWeights& w) {
  Potentials p;
  p.unary.resize(graph.nodes.size());
  p.pairwise.resize(graph.edges.size());
  for (size_t i = 0; i < graph.nodes.size(); ++i)
    for (int k = 0; k < 2; ++k) p.unary[i][k] = w.node.row(k).dot(graph.nodes[i].x);
  for (size_t e = 0; e < graph.edges.size(); ++e)
    for (int k = 0; k < 2; ++k) p.pairwise[e][k] = w.edge.row(k).dot(graph.edges[e].x);
  return p;
}

double mapScore(const MrfGraph& graph, const Potentials& p, const std::vector<int>& y) {
  double s = 0.0;
  for (size_t i = 0; i < graph.nodes.size(); ++i) s += p.unary[i][y[i]];
  for (size_t e = 0; e < graph.edges.size(); ++e)
    if (y[graph.edges[e].i] == y[graph.edges[e].j]) s += p.pairwise[e][y[graph.edges[e].i]];
  return s;
}

namespace {
// Minimum of the energy -score by a cut: y_i = 1 (victim) for nodes on the sink side. clamp: node -> forced label.
std::vector<int> minCut(const MrfGraph& graph, const Potentials& p, int clamp_node = -1, int clamp_label = 0) {
  using Traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
  using Graph = boost::adjacency_list<
      boost::vecS, boost::vecS, boost::directedS,
      boost::property<
          boost::vertex_index_t, long,
          boost::property<boost::vertex_color_t, boost::default_color_type,
                          boost::property<boost::vertex_distance_t, long,
                                          boost::property<boost::vertex_predecessor_t, Traits::edge_descriptor>>>>,
      boost::property<boost::edge_capacity_t, double,
                      boost::property<boost::edge_residual_capacity_t, double,
                                      boost::property<boost::edge_reverse_t, Traits::edge_descriptor>>>>;
  const size_t n = graph.nodes.size();
  std::vector<int> labels(n, 0);
  if (n == 0) return labels;
  // Energy E(y) = sum_i c_i y_i + sum_(ij) w_ij (1 - y_i) y_j + const (Kolmogorov-Zabih): for the table
  // E(0,0) = -r0, E(1,1) = -r1, else 0 this gives c_i += r0, c_j -= r1, w_ij = r0 + r1, plus the unaries.
  std::vector<double> c(n, 0.0);
  for (size_t i = 0; i < n; ++i) c[i] = p.unary[i][0] - p.unary[i][1];  // E_i(1) - E_i(0)
  Graph g(n + 2);
  const size_t s = n, t = n + 1;
  auto cap = boost::get(boost::edge_capacity, g);
  auto rev = boost::get(boost::edge_reverse, g);
  auto addEdge = [&](size_t a, size_t b, double w) {
    auto e1 = boost::add_edge(a, b, g).first, e2 = boost::add_edge(b, a, g).first;
    cap[e1] = w, cap[e2] = 0.0, rev[e1] = e2, rev[e2] = e1;
  };
  for (size_t e = 0; e < graph.edges.size(); ++e) {
    const double r0 = std::max(0.0, p.pairwise[e][0]), r1 = std::max(0.0, p.pairwise[e][1]);
    const size_t i = graph.edges[e].i, j = graph.edges[e].j;
    c[i] += r0;
    c[j] -= r1;
    if (r0 + r1 > 0.0) addEdge(i, j, r0 + r1);
  }
  const double big = 1e12;
  for (size_t i = 0; i < n; ++i) {
    double ci = c[i];
    if (static_cast<int>(i) == clamp_node) ci = clamp_label == 1 ? -big : big;
    if (ci > 0.0)
      addEdge(s, i, ci);  // paid when i is on the sink side (y = 1)
    else if (ci < 0.0)
      addEdge(i, t, -ci);  // paid when i is on the source side (y = 0)
  }
  boost::boykov_kolmogorov_max_flow(g, s, t);
  auto color = boost::get(boost::vertex_color, g);
  const auto source_color = boost::get(color, s);
  for (size_t i = 0; i < n; ++i) labels[i] = boost::get(color, i) == source_color ? 0 : 1;
  return labels;
}
}  // namespace

std::vector<int> mapMinCut(const MrfGraph& graph, const Potentials& p) { return minCut(graph, p); }

std::vector<int> mapLp(const MrfGraph& graph, const Potentials& p, double* objective, std::string* error) {
  const int n = static_cast<int>(graph.nodes.size()), m = static_cast<int>(graph.edges.size());
  if (n == 0) {
    if (objective) *objective = 0.0;
    return {};
  }
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MAX);
  // Columns: y_i^k at 2i + k, y_ij^k at 2n + 2e + k; all in [0, 1].
  glp_add_cols(lp, 2 * n + 2 * m);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 2; ++k) glp_set_obj_coef(lp, 1 + 2 * i + k, p.unary[i][k]);
  for (int e = 0; e < m; ++e)
    for (int k = 0; k < 2; ++k) glp_set_obj_coef(lp, 1 + 2 * n + 2 * e + k, p.pairwise[e][k]);
  for (int col = 1; col <= 2 * n + 2 * m; ++col) glp_set_col_bnds(lp, col, GLP_DB, 0.0, 1.0);
  // Rows: sum_k y_i^k = 1; y_ij^k - y_i^k <= 0; y_ij^k - y_j^k <= 0.
  glp_add_rows(lp, n + 4 * m);
  std::vector<int> ia{0}, ja{0};
  std::vector<double> ar{0.0};
  auto put = [&](int row, int col, double v) { ia.push_back(row), ja.push_back(col), ar.push_back(v); };
  for (int i = 0; i < n; ++i) {
    glp_set_row_bnds(lp, 1 + i, GLP_FX, 1.0, 1.0);
    put(1 + i, 1 + 2 * i, 1.0);
    put(1 + i, 2 + 2 * i, 1.0);
  }
  for (int e = 0; e < m; ++e)
    for (int k = 0; k < 2; ++k)
      for (int end = 0; end < 2; ++end) {
        const int row = 1 + n + 4 * e + 2 * k + end;
        const int node = end == 0 ? graph.edges[e].i : graph.edges[e].j;
        glp_set_row_bnds(lp, row, GLP_UP, 0.0, 0.0);
        put(row, 1 + 2 * n + 2 * e + k, 1.0);
        put(row, 1 + 2 * node + k, -1.0);
      }
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF;
  const int rc = glp_simplex(lp, &parm);
  std::vector<int> labels;
  if (rc != 0 || glp_get_status(lp) != GLP_OPT) {
    if (error) *error = "GLPK simplex failed (code " + std::to_string(rc) + ")";
  } else {
    labels.resize(n);
    for (int i = 0; i < n; ++i) labels[i] = glp_get_col_prim(lp, 2 + 2 * i) > 0.5 ? 1 : 0;
    if (objective) *objective = glp_get_obj_val(lp);
  }
  glp_delete_prob(lp);
  return labels;
}

bool mapSolverFromName(const std::string& name, MapSolver* out) {
  if (name == "mincut") return *out = MapSolver::MINCUT, true;
  if (name == "lp") return *out = MapSolver::LP, true;
  return false;
}

std::vector<double> nodeConfidence(const MrfGraph& graph, const Potentials& p, const std::vector<int>& labels) {
  std::vector<double> conf(graph.nodes.size(), 0.0);
  const double best = mapScore(graph, p, labels);
  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    const std::vector<int> other = minCut(graph, p, static_cast<int>(i), 1 - labels[i]);
    const double margin = best - mapScore(graph, p, other);  // >= 0
    const double p_label = 1.0 / (1.0 + std::exp(-margin));
    conf[i] = labels[i] == 1 ? p_label : 1.0 - p_label;
  }
  return conf;
}

std::string activeNames(const EdgeVocabulary& v, uint32_t active) {
  std::string s;
  for (size_t c = 0; c < v.size(); ++c)
    if (active >> c & 1u) s += (s.empty() ? "" : "+") + v.concepts[c].name;
  return s.empty() ? "none" : s;
}

bool modelFromYaml(const std::string& text, MrfModel* out, std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) { return fail(std::string("model does not parse: ") + e.what()); }
  if (!root.IsMap()) return fail("model is not a YAML map");
  MrfModel m;
  try {
    if (root["edge_types"]) {
      m.vocabulary.concepts.clear();
      for (const YAML::Node& c : root["edge_types"]) {
        EdgeVocabulary::Concept concept;
        concept.name = c["name"].as<std::string>();
        for (const YAML::Node& pair : c["pairs"]) {
          if (pair.size() != 2) return fail("edge type " + concept.name + ": a pair needs two evidence types");
          std::array<int, 2> tp;
          for (int k = 0; k < 2; ++k) {
            tp[k] = evidenceTypeFromName(pair[k].as<std::string>());
            if (tp[k] < 0)
              return fail("edge type " + concept.name + ": unknown evidence type " + pair[k].as<std::string>());
          }
          concept.pairs.push_back(tp);
        }
        m.vocabulary.concepts.push_back(concept);
      }
      if (m.vocabulary.size() > 31) return fail("at most 31 edge types");
    }
    for (const YAML::Node& a : root["active_edge_types"]) {
      const int c = m.vocabulary.find(a.as<std::string>());
      if (c < 0) return fail("unknown edge type " + a.as<std::string>() + " in active_edge_types");
      m.active |= 1u << c;
    }
    if (root["neighbours"]) m.options.neighbours = root["neighbours"].as<int>();
    if (root["max_distance"]) m.options.max_distance = root["max_distance"].as<double>();
    if (m.options.neighbours < 0 || !(m.options.max_distance > 0.0))
      return fail("neighbours must be >= 0 and max_distance > 0 m");
    const int nf = edgeFeatureCount(m.vocabulary);
    m.weights = MrfWeights::zero(nf);
    auto readRows = [&](const char* key, Eigen::MatrixXd* w, int cols) {
      const YAML::Node rows = root[key];
      if (!rows || rows.size() != 2) return fail(std::string(key) + " needs two rows (not victim, victim)");
      for (int k = 0; k < 2; ++k) {
        if (static_cast<int>(rows[k].size()) != cols)
          return fail(std::string(key) + " row " + std::to_string(k) + " needs " + std::to_string(cols) + " values");
        for (int f = 0; f < cols; ++f) (*w)(k, f) = rows[k][f].as<double>();
      }
      return true;
    };
    if (!readRows("node_weights", &m.weights.node, kNodeFeatures)) return false;
    if (!readRows("edge_weights", &m.weights.edge, nf)) return false;
    if (!m.weights.node.allFinite() || !m.weights.edge.allFinite()) return fail("weights must be finite");
    if ((m.weights.edge.array() < 0.0).any()) return fail("edge weights must be >= 0 (associative model)");
    if (root["note"]) m.note = root["note"].as<std::string>();
  } catch (const YAML::Exception& e) { return fail(std::string("model has a malformed entry: ") + e.what()); }
  *out = m;
  return true;
}

bool loadModel(const std::string& path, MrfModel* out, std::string* error) {
  std::ifstream f(path);
  if (!f) {
    if (error) *error = "cannot open model file " + path;
    return false;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  if (!modelFromYaml(ss.str(), out, error)) {
    if (error) *error = path + ": " + *error;
    return false;
  }
  return true;
}

std::string modelToYaml(const MrfModel& m) {
  YAML::Emitter y;
  y << YAML::BeginMap;
  if (!m.note.empty()) y << YAML::Key << "note" << YAML::Value << m.note;
  y << YAML::Key << "edge_types" << YAML::Value << YAML::BeginSeq;
  for (const auto& c : m.vocabulary.concepts) {
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << c.name << YAML::Key << "pairs"
      << YAML::Value << YAML::BeginSeq;
    for (const auto& p : c.pairs)
      y << YAML::BeginSeq << evidenceTypeName(p[0]) << evidenceTypeName(p[1]) << YAML::EndSeq;
    y << YAML::EndSeq << YAML::EndMap;
  }
  y << YAML::EndSeq;
  y << YAML::Key << "active_edge_types" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (size_t c = 0; c < m.vocabulary.size(); ++c)
    if (m.active >> c & 1u) y << m.vocabulary.concepts[c].name;
  y << YAML::EndSeq;
  y << YAML::Key << "neighbours" << YAML::Value << m.options.neighbours;
  y << YAML::Key << "max_distance" << YAML::Value << m.options.max_distance;
  auto rows = [&](const char* key, const Eigen::MatrixXd& w) {
    y << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (int k = 0; k < 2; ++k) {
      y << YAML::Flow << YAML::BeginSeq;
      for (int f = 0; f < w.cols(); ++f) y << std::round(w(k, f) * 1e6) / 1e6;
      y << YAML::EndSeq;
    }
    y << YAML::EndSeq;
  };
  rows("node_weights", m.weights.node);
  rows("edge_weights", m.weights.edge);
  y << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

}  // namespace rescue_victim
