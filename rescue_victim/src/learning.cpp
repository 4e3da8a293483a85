#include "rescue_victim/learning.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numeric>
#include <random>
#include <set>
#include <sstream>
#include <unordered_map>

namespace rescue_victim {

const char* imageSetName(int set) {
  static const char* names[] = {"human", "faked", "both", "empty"};
  return set >= 0 && set <= SET_EMPTY ? names[set] : "";
}
int imageSetFromName(const std::string& name) {
  for (int s = 0; s <= SET_EMPTY; ++s)
    if (name == imageSetName(s)) return s;
  return -1;
}

Eigen::VectorXd jointFeatures(const MrfGraph& g, const std::vector<int>& y, int nf) {
  Eigen::VectorXd psi = Eigen::VectorXd::Zero(2 * kNodeFeatures + 2 * nf);
  for (size_t i = 0; i < g.nodes.size(); ++i) psi.segment(y[i] * kNodeFeatures, kNodeFeatures) += g.nodes[i].x;
  for (const MrfEdge& e : g.edges)
    if (y[e.i] == y[e.j]) psi.segment(2 * kNodeFeatures + y[e.i] * nf, nf) += e.x;
  return psi;
}

namespace {
// Euclidean projection onto {a >= 0, sum a <= C}.
Eigen::VectorXd projectCappedSimplex(const Eigen::VectorXd& v, double C) {
  Eigen::VectorXd a = v.cwiseMax(0.0);
  if (a.sum() <= C) return a;
  std::vector<double> s(v.data(), v.data() + v.size());
  std::sort(s.begin(), s.end(), std::greater<double>());
  double cum = 0.0, theta = 0.0;
  for (size_t k = 0; k < s.size(); ++k) {
    cum += s[k];
    const double t = (cum - C) / double(k + 1);
    if (s[k] - t > 0.0) theta = t;
  }
  return (v.array() - theta).cwiseMax(0.0).matrix();
}

// w = P(A alpha): the edge weights clamped at 0 from below (the associative constraint's multipliers).
Eigen::VectorXd clampEdges(Eigen::VectorXd w, int edge_begin) {
  for (int k = edge_begin; k < w.size(); ++k) w[k] = std::max(0.0, w[k]);
  return w;
}
}  // namespace

MrfWeights trainMaxMargin(const std::vector<MrfGraph>& graphs, const std::vector<std::vector<int>>& labels, int nf,
                          const TrainOptions& o, TrainReport* report) {
  const int dim = 2 * kNodeFeatures + 2 * nf, edge_begin = 2 * kNodeFeatures;
  const double n = std::max<size_t>(1, graphs.size());
  std::vector<Eigen::VectorXd> psi_true(graphs.size());
  for (size_t g = 0; g < graphs.size(); ++g) psi_true[g] = jointFeatures(graphs[g], labels[g], nf);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(dim), alpha;
  std::vector<Eigen::VectorXd> planes;
  std::vector<double> offsets;
  TrainReport r;
  for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
    // The most violated constraint: loss-augmented MAP of every image (exact: associative, K = 2).
    const MrfWeights mw = MrfWeights::fromFlat(w, nf);
    Eigen::VectorXd a = Eigen::VectorXd::Zero(dim);
    double b = 0.0;
    for (size_t g = 0; g < graphs.size(); ++g) {
      Potentials p = potentials(graphs[g], mw);
      for (size_t i = 0; i < graphs[g].nodes.size(); ++i) {
        const int t = labels[g][i];
        p.unary[i][1 - t] += t == 1 ? o.false_negative_loss : o.false_positive_loss;
      }
      const std::vector<int> y = mapMinCut(graphs[g], p);
      double loss = 0.0;
      for (size_t i = 0; i < y.size(); ++i)
        if (y[i] != labels[g][i]) loss += labels[g][i] == 1 ? o.false_negative_loss : o.false_positive_loss;
      if (loss == 0.0) continue;
      a += psi_true[g] - jointFeatures(graphs[g], y, nf);
      b += loss;
    }
    a /= n, b /= n;
    const double violation = b - w.dot(a);
    if (violation <= r.slack + o.epsilon) {
      r.converged = true;
      break;
    }
    planes.push_back(a);
    offsets.push_back(b);
    // The dual of min ||w||^2 / 2 + C xi  s.t.  w . a_j >= b_j - xi, w_e >= 0, over the planes so far:
    // max_alpha  sum alpha_j b_j - ||P(A alpha)||^2 / 2,  alpha >= 0, sum alpha <= C (projected gradient, warm start).
    const int m = static_cast<int>(planes.size());
    Eigen::MatrixXd A(dim, m);
    for (int j = 0; j < m; ++j) A.col(j) = planes[j];
    Eigen::VectorXd bv = Eigen::Map<Eigen::VectorXd>(offsets.data(), m);
    Eigen::VectorXd prev = alpha;
    alpha = Eigen::VectorXd::Zero(m);
    if (prev.size()) alpha.head(prev.size()) = prev;
    // Accelerated projected gradient (FISTA; the gradient is Lipschitz with L <= ||A||_F^2), warm-started.
    const double L = std::max(1e-12, A.squaredNorm());
    Eigen::VectorXd z = alpha;
    double tk = 1.0;
    for (int it = 0; it < 1500; ++it) {
      const Eigen::VectorXd wv = clampEdges(A * z, edge_begin);
      const Eigen::VectorXd next = projectCappedSimplex(z + (bv - A.transpose() * wv) / L, o.C);
      const double tn = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * tk * tk));
      z = next + ((tk - 1.0) / tn) * (next - alpha);
      const double change = (next - alpha).lpNorm<Eigen::Infinity>();
      alpha = next;
      tk = tn;
      if (change < 1e-9 * std::max(1.0, o.C)) break;
    }
    w = clampEdges(A * alpha, edge_begin);
    r.slack = 0.0;
    for (int j = 0; j < m; ++j) r.slack = std::max(r.slack, bv[j] - w.dot(A.col(j)));
  }
  if (report) *report = r;
  return MrfWeights::fromFlat(w, nf);
}

AreaCount areaAccuracy(const LabelledImage& img, const std::vector<int>& predicted) {
  // On a grid of 4 x 4 px cells: the unions of boxes are counted cell by cell.
  const int cell = 4, gw = (img.width + cell - 1) / cell, gh = (img.height + cell - 1) / cell;
  cv::Mat domain = cv::Mat::zeros(gh, gw, CV_8U), truth = domain.clone(), pred = domain.clone();
  for (size_t i = 0; i < img.frames.size(); ++i) {
    const cv::Rect& b = img.frames[i].box_color;
    if (b.area() <= 0) continue;
    const cv::Rect g = cv::Rect(cv::Point(b.x / cell, b.y / cell),
                                cv::Point((b.x + b.width + cell - 1) / cell, (b.y + b.height + cell - 1) / cell)) &
                       cv::Rect(0, 0, gw, gh);
    domain(g).setTo(1);
    if (img.labels[i] == 1) truth(g).setTo(1);
    if (predicted[i] == 1) pred(g).setTo(1);
  }
  AreaCount a;
  a.total = cv::countNonZero(domain);
  cv::Mat agree = (truth == pred) & (domain > 0);
  a.correct = cv::countNonZero(agree);
  return a;
}

namespace {
std::vector<MrfGraph> graphsOf(const std::vector<LabelledImage>& data, const std::vector<int>& idx,
                               const EdgeVocabulary& v, uint32_t active, const MrfOptions& mrf,
                               std::vector<std::vector<int>>* labels) {
  std::vector<MrfGraph> g;
  for (int k : idx) {
    g.push_back(buildGraph(data[k].frames, data[k].width, data[k].height, v, active, mrf));
    labels->push_back(data[k].labels);
  }
  return g;
}

std::vector<int> solve(const MrfGraph& g, const Potentials& p, MapSolver solver) {
  if (solver == MapSolver::LP) {
    std::vector<int> y = mapLp(g, p);
    if (y.size() == g.nodes.size()) return y;
  }
  return mapMinCut(g, p);
}
}  // namespace

std::vector<int> classify(const MrfModel& model, const LabelledImage& image, MapSolver solver) {
  const MrfGraph g = buildGraph(image.frames, image.width, image.height, model.vocabulary, model.active, model.options);
  return solve(g, potentials(g, model.weights), solver);
}

MrfModel trainModel(const std::vector<LabelledImage>& data, const EdgeVocabulary& v, uint32_t active,
                    const MrfOptions& mrf, const TrainOptions& train, TrainReport* report) {
  std::vector<int> all(data.size());
  std::iota(all.begin(), all.end(), 0);
  std::vector<std::vector<int>> labels;
  const std::vector<MrfGraph> graphs = graphsOf(data, all, v, active, mrf, &labels);
  MrfModel m;
  m.vocabulary = v;
  m.active = active;
  m.options = mrf;
  m.weights = trainMaxMargin(graphs, labels, edgeFeatureCount(v), train, report);
  return m;
}

CvResult crossValidate(const std::vector<LabelledImage>& data, const EdgeVocabulary& v, uint32_t active,
                       const MrfOptions& mrf, const TrainOptions& train, MapSolver solver, int folds) {
  CvResult r;
  r.active = active;
  r.predictions.resize(data.size());
  double seconds = 0.0;
  int timed = 0;
  AreaCount area;
  long correct = 0, frames = 0;
  for (int f = 0; f < folds; ++f) {
    std::vector<int> tr, te;
    for (size_t k = 0; k < data.size(); ++k) (data[k].fold % folds == f ? te : tr).push_back(static_cast<int>(k));
    if (te.empty()) continue;
    std::vector<std::vector<int>> labels;
    const std::vector<MrfGraph> graphs = graphsOf(data, tr, v, active, mrf, &labels);
    MrfModel m;
    m.vocabulary = v, m.active = active, m.options = mrf;
    m.weights = trainMaxMargin(graphs, labels, edgeFeatureCount(v), train);
    const auto t0 = std::chrono::steady_clock::now();
    for (int k : te) r.predictions[k] = classify(m, data[k], solver);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    timed += static_cast<int>(te.size());
    for (int k : te) {
      const AreaCount a = areaAccuracy(data[k], r.predictions[k]);
      area.correct += a.correct, area.total += a.total;
      for (size_t i = 0; i < data[k].labels.size(); ++i) correct += r.predictions[k][i] == data[k].labels[i];
      frames += static_cast<long>(data[k].labels.size());
    }
  }
  r.area_accuracy_pct = area.pct();
  r.frame_accuracy_pct = frames ? 100.0 * correct / frames : 100.0;
  r.inference_ms = timed ? 1000.0 * seconds / timed : 0.0;
  return r;
}

GaResult geneticSelect(const std::function<double(uint32_t)>& score, const GaOptions& o) {
  GaResult r;
  std::mt19937_64 rng(o.seed);
  const uint32_t full = o.bits >= 32 ? 0xffffffffu : (1u << o.bits) - 1u;
  const double pm = o.mutation > 0.0 ? o.mutation : 1.0 / std::max(1, o.bits);
  std::unordered_map<uint32_t, double> memo;
  bool stopped = false;
  auto eval = [&](uint32_t mask) {
    auto it = memo.find(mask);
    if (it != memo.end()) return it->second;
    if (r.evaluations >= o.max_evaluations || stopped) return -1e300;  // budget spent: not evaluated
    const double s = score(mask);
    memo[mask] = s;
    r.order.push_back(mask);
    ++r.evaluations;
    if (s > r.best_score) r.best_score = s, r.best = mask, r.evaluations_to_best = r.evaluations;
    if (o.stop_when && o.stop_when(mask)) stopped = true;
    return s;
  };
  std::uniform_int_distribution<uint32_t> any(0, full);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<uint32_t> pop(o.population);
  std::vector<double> fit(o.population);
  for (int i = 0; i < o.population; ++i) pop[i] = any(rng), fit[i] = eval(pop[i]);
  int stale = 0;
  double best_seen = r.best_score;
  for (r.generations = 0;
       r.generations < o.max_generations && !stopped && r.evaluations < o.max_evaluations && stale < o.patience;
       ++r.generations) {
    auto tournament = [&]() {
      std::uniform_int_distribution<int> pick(0, o.population - 1);
      const int a = pick(rng), b = pick(rng);
      return fit[a] >= fit[b] ? pop[a] : pop[b];
    };
    std::vector<uint32_t> next{r.best};  // elitism
    while (static_cast<int>(next.size()) < o.population) {
      const uint32_t p1 = tournament(), p2 = tournament();
      std::uniform_int_distribution<int> cut(1, std::max(1, o.bits - 1));
      const int c = cut(rng);
      const uint32_t low = (1u << c) - 1u;
      uint32_t child = ((p1 & low) | (p2 & ~low)) & full;
      for (int b = 0; b < o.bits; ++b)
        if (u01(rng) < pm) child ^= 1u << b;
      next.push_back(child);
    }
    pop = next;
    for (int i = 0; i < o.population; ++i) fit[i] = eval(pop[i]);
    if (r.best_score > best_seen)
      best_seen = r.best_score, stale = 0;
    else
      ++stale;
  }
  return r;
}

struct SvmBaseline::Impl {
  cv::Ptr<cv::ml::SVM> svm;
  cv::Mat mean, scale;
  static cv::Mat rows(const LabelledImage& img) {
    cv::Mat x(static_cast<int>(img.frames.size()), kNodeFeatures, CV_32F);
    for (size_t i = 0; i < img.frames.size(); ++i) {
      const Eigen::VectorXd f = nodeFeatures(img.frames[i], img.width, img.height);
      for (int k = 0; k < kNodeFeatures; ++k) x.at<float>(static_cast<int>(i), k) = static_cast<float>(f[k]);
    }
    return x;
  }
};

SvmBaseline::SvmBaseline() : impl_(new Impl) {}
SvmBaseline::~SvmBaseline() { delete impl_; }

bool SvmBaseline::train(const std::vector<LabelledImage>& data, const std::vector<int>& idx) {
  cv::Mat x, y;
  for (int k : idx) {
    if (data[k].frames.empty()) continue;
    x.push_back(Impl::rows(data[k]));
    for (int l : data[k].labels) y.push_back(l);
  }
  if (x.rows < 2) return false;
  cv::reduce(x, impl_->mean, 0, cv::REDUCE_AVG);
  cv::Mat centred = x - cv::repeat(impl_->mean, x.rows, 1), sq;
  cv::reduce(centred.mul(centred), sq, 0, cv::REDUCE_AVG);
  cv::sqrt(sq, impl_->scale);
  impl_->scale = cv::max(impl_->scale, 1e-6);
  const cv::Mat z = centred / cv::repeat(impl_->scale, x.rows, 1);
  impl_->svm = cv::ml::SVM::create();
  impl_->svm->setType(cv::ml::SVM::C_SVC);
  impl_->svm->setKernel(cv::ml::SVM::RBF);
  impl_->svm->setC(1.0);
  impl_->svm->setGamma(1.0 / kNodeFeatures);
  impl_->svm->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 20000, 1e-4));
  return impl_->svm->train(z, cv::ml::ROW_SAMPLE, y);
}

std::vector<int> SvmBaseline::predict(const LabelledImage& img) const {
  std::vector<int> out(img.frames.size(), 0);
  if (!impl_->svm || img.frames.empty()) return out;
  const cv::Mat x = Impl::rows(img);
  const cv::Mat z = (x - cv::repeat(impl_->mean, x.rows, 1)) / cv::repeat(impl_->scale, x.rows, 1);
  cv::Mat res;
  impl_->svm->predict(z, res);
  for (int i = 0; i < res.rows; ++i) out[i] = res.at<float>(i) > 0.5f ? 1 : 0;
  return out;
}

namespace {
bool readCamera(const YAML::Node& n, PinholeCamera* c) {
  if (!n) return false;
  *c = PinholeCamera::fromFov(n["width"].as<int>(), n["height"].as<int>(), n["fov"].as<double>());
  if (n["x"]) c->pose.translation() = Eigen::Vector3d(n["x"].as<double>(), n["y"].as<double>(), n["z"].as<double>());
  return c->valid();
}
}  // namespace

bool loadDataset(const std::string& dir, const DatasetOptions& options, std::vector<LabelledImage>* out,
                 std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  std::ifstream scenes(dir + "/scenes.csv");
  if (!scenes) return fail("no scenes.csv in " + dir + " (see the layout in rescue_victim/README.md)");
  std::string line;
  std::getline(scenes, line);  // header: scene,fold,set
  EvidenceExtractor extractor(options.extractor);
  std::string face_error;
  if (!extractor.loadFaces(&face_error)) return fail(face_error);
  out->clear();
  while (std::getline(scenes, line)) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string scene, fold, set;
    std::getline(ss, scene, ',');
    std::getline(ss, fold, ',');
    std::getline(ss, set, ',');
    LabelledImage img;
    img.scene = scene;
    try {
      img.fold = std::stoi(fold);
    } catch (...) { return fail("scenes.csv: bad fold in line '" + line + "'"); }
    img.set = imageSetFromName(set);
    if (img.set < 0) return fail("scenes.csv: unknown image set '" + set + "' (human, faked, both, empty)");
    const std::string sd = dir + "/" + scene;
    PinholeCamera color, thermal;
    int sequence = 1;
    try {
      const YAML::Node cam = YAML::LoadFile(sd + "/camera.yaml");
      if (!readCamera(cam["color"], &color) || !readCamera(cam["thermal"], &thermal))
        return fail(sd + "/camera.yaml: color and thermal need width, height and fov");
      if (cam["frames"]) sequence = std::max(1, cam["frames"].as<int>());
    } catch (const YAML::Exception& e) { return fail(sd + "/camera.yaml: " + e.what()); }
    extractor.resetMotion();
    cv::Mat bgr, ir;
    for (int k = 0; k < sequence; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "_%03d.png", k);
      bgr = cv::imread(sd + "/color" + name, cv::IMREAD_COLOR);
      ir = cv::imread(sd + "/thermal" + name, cv::IMREAD_GRAYSCALE);
      if (bgr.empty()) return fail("cannot read " + sd + "/color" + name);
      if (k + 1 < sequence) extractor.observe(bgr, ir, false);
    }
    img.width = bgr.cols, img.height = bgr.rows;
    char last[32];
    std::snprintf(last, sizeof last, "_%03d.png", sequence - 1);
    img.color_path = sd + "/color" + last;
    img.thermal_path = sd + "/thermal" + last;
    img.frames = extractor.extract(bgr, ir, false);
    std::vector<Eigen::Vector3d> scan;
    std::ifstream sc(sd + "/scan.csv");
    std::string row;
    std::getline(sc, row);
    while (std::getline(sc, row)) {
      double x, y, z;
      if (std::sscanf(row.c_str(), "%lf,%lf,%lf", &x, &y, &z) == 3) scan.emplace_back(x, y, z);
    }
    extractor.place(&img.frames, color, thermal, scan);
    const cv::Mat lc = cv::imread(sd + "/label_color.png", cv::IMREAD_GRAYSCALE);
    const cv::Mat lt = cv::imread(sd + "/label_thermal.png", cv::IMREAD_GRAYSCALE);
    if (lc.empty()) return fail("cannot read " + sd + "/label_color.png");
    for (const Evidence& e : img.frames) {
      const cv::Mat& label = isThermalType(e.type) && !lt.empty() ? lt : lc;
      const cv::Rect b =
          (isThermalType(e.type) && lt.empty() ? e.box_color : e.box) & cv::Rect(0, 0, label.cols, label.rows);
      const double on_human = b.area() > 0 ? cv::countNonZero(label(b) == 1) / double(b.area()) : 0.0;
      img.labels.push_back(on_human >= options.positive_overlap ? 1 : 0);
    }
    out->push_back(img);
  }
  if (out->empty()) return fail(dir + "/scenes.csv lists no scene");
  return true;
}

}  // namespace rescue_victim
