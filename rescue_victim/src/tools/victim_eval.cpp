// Evaluation of the victim detector against its baselines on a labelled data set (thesis Table 7.2, SPEC.md 10.5):
// wrongly classified evidence frames per image set for the MRF (the model's edge types, weights learnt on the
// training folds) and the SVM on the same node features, image-wise alarm rates, and OpenCV's HOG people detector
// on the colour images. 3-fold cross-validation by the scenes' folds, or --test DIR: train on --data, test there.
//   victim_eval --data DIR --model MODEL.yaml [--test DIR] [--real IMAGES_DIR] [--speed] [--json]
// --real: the real photographs as smoke tests (faces/, thermal/ of the shared data). --speed: frames per second of
// the whole pipeline (extraction on both cameras, registration, MRF) on one core, MRF ms by LP and by min-cut.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <numeric>
#include <sstream>

#include "tool_args.h"

using namespace rescue_victim;

namespace {
struct Counts {
  long fp = 0, fn = 0, frames = 0;
  double err() const { return frames ? 100.0 * (fp + fn) / frames : 0.0; }
};
struct Alarms {
  int human_images = 0, human_alarms = 0, human_correct = 0, faked_images = 0, faked_alarms = 0;
  int human_without_evidence = 0;
};

void tally(const LabelledImage& img, const std::vector<int>& y, Counts* per_set, Alarms* a) {
  bool alarm = false, correct = false;
  for (size_t i = 0; i < y.size(); ++i) {
    Counts& c = per_set[img.set];
    ++c.frames;
    if (y[i] == 1 && img.labels[i] == 0) ++c.fp;
    if (y[i] == 0 && img.labels[i] == 1) ++c.fn;
    alarm |= y[i] == 1;
    correct |= y[i] == 1 && img.labels[i] == 1;
  }
  // Images with humans count where the extractor found evidence on them: without any, no detector can alarm (those
  // are the extractor's misses, counted apart).
  const bool evidence = std::find(img.labels.begin(), img.labels.end(), 1) != img.labels.end();
  if (img.hasHuman() && !evidence) ++a->human_without_evidence;
  if (img.hasHuman() && evidence) ++a->human_images, a->human_alarms += alarm, a->human_correct += correct;
  if (img.set == SET_FAKED) ++a->faked_images, a->faked_alarms += alarm;
}

double pct(int a, int b) { return b ? 100.0 * a / b : 0.0; }

std::vector<LabelledImage> loadOrExit(const ToolArgs& args, const std::string& key) {
  return loadDataOrExit(args.get(key), args.get("--cascade"));
}

// The colour image of the real photographs at the camera's width (320 px), the thermal ones at 160 px, as mono
// (the FLIR palette's luminance rises with temperature).
cv::Mat resizedTo(const cv::Mat& m, int width) {
  cv::Mat out;
  cv::resize(m, out, cv::Size(width, m.rows * width / m.cols), 0, 0, cv::INTER_AREA);
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  const ToolArgs args(argc, argv, {"--data", "--model", "--test", "--real", "--cascade"},
                      {"--speed", "--json", "--by-type"},
                      "victim_eval --data DIR --model MODEL.yaml [--test DIR] [--real DIR] [--speed] [--json]");
  if (!args.has("--data") || !args.has("--model")) {
    std::cerr << "victim_eval: --data and --model are required\n";
    return 2;
  }
  MrfModel model;
  std::string error;
  if (!loadModel(args.get("--model"), &model, &error)) {
    std::cerr << "error: " << error << "\n";
    return 1;
  }
  const std::vector<LabelledImage> data = loadOrExit(args, "--data");
  std::vector<LabelledImage> test;
  if (args.has("--test")) test = loadOrExit(args, "--test");
  long frames = 0, positives = 0;
  for (const LabelledImage& img : data) {
    frames += static_cast<long>(img.frames.size());
    positives += std::accumulate(img.labels.begin(), img.labels.end(), 0L);
  }
  std::cout << data.size() << " images, " << frames << " evidence frames (" << positives << " on humans) in "
            << args.get("--data") << "\n";
  std::cout << "MRF edge types: " << activeNames(model.vocabulary, model.active) << "\n";

  // Predictions of the held-out images.
  std::vector<std::vector<int>> mrf, svm;
  const std::vector<LabelledImage>& evaluated = test.empty() ? data : test;
  TrainOptions t;
  if (test.empty()) {
    mrf = crossValidate(data, model.vocabulary, model.active, model.options, t, MapSolver::MINCUT).predictions;
    svm.resize(data.size());
    for (int f = 0; f < 3; ++f) {
      std::vector<int> tr;
      for (size_t k = 0; k < data.size(); ++k)
        if (data[k].fold % 3 != f) tr.push_back(static_cast<int>(k));
      SvmBaseline s;
      s.train(data, tr);
      for (size_t k = 0; k < data.size(); ++k)
        if (data[k].fold % 3 == f) svm[k] = s.predict(data[k]);
    }
  } else {
    const MrfModel trained = trainModel(data, model.vocabulary, model.active, model.options, t);
    std::vector<int> all(data.size());
    std::iota(all.begin(), all.end(), 0);
    SvmBaseline s;
    s.train(data, all);
    for (const LabelledImage& img : test)
      mrf.push_back(classify(trained, img, MapSolver::MINCUT)), svm.push_back(s.predict(img));
  }
  if (args.flag("--by-type")) {
    // Errors per evidence type (a diagnosis of the data set and the features).
    long fp[kEvidenceTypes] = {0}, fn[kEvidenceTypes] = {0}, pos[kEvidenceTypes] = {0}, neg[kEvidenceTypes] = {0};
    for (size_t k = 0; k < evaluated.size(); ++k)
      for (size_t i = 0; i < mrf[k].size(); ++i) {
        const int ty = evaluated[k].frames[i].type, l = evaluated[k].labels[i];
        (l ? pos : neg)[ty]++;
        if (mrf[k][i] != l) (l ? fn : fp)[ty]++;
      }
    std::cout << "| Type | on humans | MRF FN | elsewhere | MRF FP |\n|---|---|---|---|---|\n";
    for (int ty = 0; ty < kEvidenceTypes; ++ty)
      std::cout << "| " << evidenceTypeName(ty) << " | " << pos[ty] << " | " << fn[ty] << " | " << neg[ty] << " | "
                << fp[ty] << " |\n";
  }
  Counts cm[4], cs[4];
  Alarms am, as;
  for (size_t k = 0; k < evaluated.size(); ++k) {
    tally(evaluated[k], mrf[k], cm, &am);
    tally(evaluated[k], svm[k], cs, &as);
  }
  // HOG people detector (Dalal-Triggs, OpenCV's default model) on the colour frames, upscaled 2x: its window is
  // 64 x 128 px, taller than most people in a 320 x 240 image.
  cv::HOGDescriptor hog;
  hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  int hog_human = 0, hog_human_alarm = 0, hog_faked = 0, hog_faked_alarm = 0;
  for (const LabelledImage& img : evaluated) {
    const cv::Mat bgr = cv::imread(img.color_path, cv::IMREAD_COLOR);
    if (bgr.empty()) continue;
    cv::Mat big;
    cv::resize(bgr, big, cv::Size(), 2.0, 2.0, cv::INTER_LINEAR);
    std::vector<cv::Rect> found;
    hog.detectMultiScale(big, found, 0.0, cv::Size(8, 8), cv::Size(), 1.05, 2.0);
    if (img.hasHuman()) ++hog_human, hog_human_alarm += !found.empty();
    if (img.set == SET_FAKED) ++hog_faked, hog_faked_alarm += !found.empty();
  }

  std::cout << std::fixed << std::setprecision(1);
  std::cout << "\nWrongly classified evidence frames ("
            << (test.empty() ? "3-fold cross-validation" : "held-out data set")
            << "):\n| Image set | frames | SVM FP | SVM FN | SVM err % | MRF FP | MRF FN | MRF err % |\n"
            << "|---|---|---|---|---|---|---|---|\n";
  Counts tm, ts;
  for (int s = 0; s < 3; ++s) {
    std::cout << "| " << imageSetName(s) << " | " << cm[s].frames << " | " << cs[s].fp << " | " << cs[s].fn << " | "
              << cs[s].err() << " | " << cm[s].fp << " | " << cm[s].fn << " | " << cm[s].err() << " |\n";
    tm.fp += cm[s].fp, tm.fn += cm[s].fn, tm.frames += cm[s].frames;
    ts.fp += cs[s].fp, ts.fn += cs[s].fn, ts.frames += cs[s].frames;
  }
  std::cout << "| total | " << tm.frames << " | " << ts.fp << " | " << ts.fn << " | " << ts.err() << " | " << tm.fp
            << " | " << tm.fn << " | " << tm.err() << " |\n";
  std::cout << "\nImage-wise alarms (" << am.human_images << " images with evidence on humans; "
            << am.human_without_evidence << " more with humans but no evidence on them; " << am.faked_images
            << " faked-only):\n| Detector | images with humans: alarm % | correct alarm % | faked-only "
               "images: false alarm % |\n|---|---|---|---|\n";
  std::cout << "| MRF | " << pct(am.human_alarms, am.human_images) << " | " << pct(am.human_correct, am.human_images)
            << " | " << pct(am.faked_alarms, am.faked_images) << " |\n";
  std::cout << "| SVM | " << pct(as.human_alarms, as.human_images) << " | " << pct(as.human_correct, as.human_images)
            << " | " << pct(as.faked_alarms, as.faked_images) << " |\n";
  std::cout << "| HOG (OpenCV people detector) | " << pct(hog_human_alarm, hog_human) << " | - | "
            << pct(hog_faked_alarm, hog_faked) << " |\n";

  std::ostringstream json;
  json << std::fixed << std::setprecision(3) << "\"images\": " << evaluated.size() << ", \"frames\": " << tm.frames
       << ", \"mrf_error_pct\": " << tm.err() << ", \"svm_error_pct\": " << ts.err()
       << ", \"mrf_fake_alarm_pct\": " << pct(am.faked_alarms, am.faked_images)
       << ", \"svm_fake_alarm_pct\": " << pct(as.faked_alarms, as.faked_images)
       << ", \"hog_fake_alarm_pct\": " << pct(hog_faked_alarm, hog_faked)
       << ", \"mrf_human_alarm_pct\": " << pct(am.human_correct, am.human_images)
       << ", \"svm_human_alarm_pct\": " << pct(as.human_correct, as.human_images)
       << ", \"hog_human_alarm_pct\": " << pct(hog_human_alarm, hog_human)
       << ", \"human_images_without_evidence\": " << am.human_without_evidence;

  if (args.has("--real")) {
    // Smoke tests on real photographs: evidence found by the extractor, and the MRF's decision (no scan: the frames
    // are unplaced and their unaries decide).
    ExtractorOptions eo;
    eo.face.cascade = args.get("--cascade", kDefaultCascade);
    const MrfModel trained = trainModel(data, model.vocabulary, model.active, model.options, t);
    std::cout << "\nReal photographs (" << args.get("--real") << "):\n| Image | skin frames | face frames | heat "
              << "frames | MRF victim frames |\n|---|---|---|---|---|\n";
    const std::string dir = args.get("--real");
    const std::pair<std::string, bool> images[] = {{"faces/skimage_astronaut.png", false},
                                                   {"faces/obama.jpg", false},
                                                   {"faces/skimage_camera.png", false},
                                                   {"faces/skimage_coffee.png", false},
                                                   {"thermal/Infrared_image_of_people_in_the_laboratory.jpg", true},
                                                   {"thermal/Thermal_image_of_four_ducks_swimming.jpg", true},
                                                   {"thermal/IR_moving_car.jpg", true},
                                                   {"thermal/IR_Fussbodenheizung.jpg", true}};
    int real_ok = 0;
    for (const auto& im : images) {
      const cv::Mat raw = cv::imread(dir + "/" + im.first, cv::IMREAD_COLOR);
      if (raw.empty()) {
        std::cout << "| " << im.first << " | missing | | | |\n";
        continue;
      }
      EvidenceExtractor x(eo);
      x.loadFaces(&error);
      LabelledImage li;
      std::vector<Evidence> f;
      if (im.second) {
        cv::Mat gray;
        cv::cvtColor(resizedTo(raw, 160), gray, cv::COLOR_BGR2GRAY);
        f = x.extract(cv::Mat(), gray, false);
        li.width = 320, li.height = 2 * gray.rows;
      } else {
        const cv::Mat bgr = resizedTo(raw, 320);
        f = x.extract(bgr, cv::Mat(), false);
        li.width = bgr.cols, li.height = bgr.rows;
      }
      // Thermal boxes into the (twice as large) colour image for the features, as the robot's extractor does.
      for (Evidence& e : f)
        if (isThermalType(e.type)) e.box_color = cv::Rect(2 * e.box.x, 2 * e.box.y, 2 * e.box.width, 2 * e.box.height);
      li.frames = f;
      li.labels.assign(f.size(), 0);
      const std::vector<int> y = classify(trained, li, MapSolver::MINCUT);
      int n[kEvidenceTypes] = {0}, victims = 0;
      for (size_t i = 0; i < f.size(); ++i) ++n[f[i].type], victims += y[i];
      std::cout << "| " << im.first << " | " << n[COLOR_SKIN] << " | " << n[COLOR_FACE] << " | " << n[IR_HEAT] << " | "
                << victims << " |\n";
      const bool person =
          im.first.find("astronaut") != std::string::npos || im.first.find("obama") != std::string::npos;
      if (person && n[COLOR_FACE] + n[COLOR_SKIN] > 0) ++real_ok;
      if (im.first.find("coffee") != std::string::npos && n[COLOR_FACE] == 0) ++real_ok;
      if (im.first.find("laboratory") != std::string::npos && n[IR_HEAT] > 0) ++real_ok;
    }
    json << ", \"real_smoke_passed\": " << real_ok << ", \"real_smoke_total\": 4";
  }

  if (args.flag("--speed")) {
    // Whole pipeline per image pair on this core: both cameras' evidence, registration, graph and MAP.
    ExtractorOptions eo;
    eo.face.cascade = args.get("--cascade", kDefaultCascade);
    EvidenceExtractor x(eo);
    x.loadFaces(&error);
    const PinholeCamera color = PinholeCamera::fromFov(320, 240, 1.047),
                        thermal = PinholeCamera::fromFov(160, 120, 1.047);
    std::vector<Eigen::Vector3d> scan;
    for (int u = 0; u < 320; ++u) {
      const double a = std::atan((u + 0.5 - 160.0) / color.fx);
      scan.emplace_back(3.0 * std::sin(a), 0.2, 3.0 * std::cos(a));
    }
    std::vector<std::pair<cv::Mat, cv::Mat>> pairs;
    for (size_t k = 0; k < evaluated.size() && pairs.size() < 150; ++k)
      pairs.emplace_back(cv::imread(evaluated[k].color_path, cv::IMREAD_COLOR),
                         cv::imread(evaluated[k].thermal_path, cv::IMREAD_GRAYSCALE));
    const MrfModel trained = trainModel(data, model.vocabulary, model.active, model.options, t);
    auto pipelineSeconds = [&](EvidenceExtractor& ex) {
      const auto t0 = std::chrono::steady_clock::now();
      for (const auto& p : pairs) {
        std::vector<Evidence> f = ex.extract(p.first, p.second, false);
        ex.place(&f, color, thermal, scan);
        const MrfGraph g = buildGraph(f, 320, 240, trained.vocabulary, trained.active, trained.options);
        const std::vector<int> y = mapMinCut(g, potentials(g, trained.weights));
        (void)y;
      }
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    const double secs = pipelineSeconds(x);
    ExtractorOptions upright = eo, cycling = eo;
    upright.face.rotations = {0};
    cycling.face.rotations_per_frame = 1;  // the nodelet's default on a stream
    EvidenceExtractor xu(upright), xc(cycling);
    xu.loadFaces(&error);
    xc.loadFaces(&error);
    const double fps_upright = pairs.size() / std::max(1e-9, pipelineSeconds(xu));
    const double fps_cycling = pairs.size() / std::max(1e-9, pipelineSeconds(xc));
    const double fps = pairs.size() / std::max(1e-9, secs);
    // MRF alone on the data set's graphs, with the model's and with all edge types.
    auto mrfMs = [&](uint32_t active, MapSolver solver) {
      std::vector<MrfGraph> graphs;
      std::vector<Potentials> pots;
      for (const LabelledImage& img : evaluated) {
        graphs.push_back(buildGraph(img.frames, img.width, img.height, trained.vocabulary, active, trained.options));
        MrfWeights w = trained.weights;
        if (active != trained.active) w.edge.setConstant(0.5);
        pots.push_back(potentials(graphs.back(), w));
      }
      const auto s0 = std::chrono::steady_clock::now();
      for (size_t k = 0; k < graphs.size(); ++k)
        (void)(solver == MapSolver::LP ? mapLp(graphs[k], pots[k]) : mapMinCut(graphs[k], pots[k]));
      return 1000.0 * std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count() /
             std::max<size_t>(1, graphs.size());
    };
    const uint32_t all = (1u << trained.vocabulary.size()) - 1u;
    const double lp = mrfMs(trained.active, MapSolver::LP), mc = mrfMs(trained.active, MapSolver::MINCUT);
    const double lp_all = mrfMs(all, MapSolver::LP), mc_all = mrfMs(all, MapSolver::MINCUT);
    std::cout << std::setprecision(4) << "\nSpeed (one core, 320 x 240 colour + 160 x 120 thermal, " << pairs.size()
              << " image pairs): whole pipeline " << std::setprecision(1) << fps
              << " fps (faces upright only: " << fps_upright << " fps)\n"
              << std::setprecision(4) << "MRF MAP per image, model's edges: LP (GLPK) " << lp << " ms, min-cut " << mc
              << " ms; all edges: LP " << lp_all << " ms, min-cut " << mc_all << " ms\n";
    json << std::setprecision(4) << ", \"fps\": " << fps << ", \"fps_upright_faces_only\": " << fps_upright
         << ", \"fps_cycling_rotations\": " << fps_cycling << ", \"mrf_ms_lp\": " << lp << ", \"mrf_ms_mincut\": " << mc
         << ", \"mrf_ms_lp_all_edges\": " << lp_all << ", \"mrf_ms_mincut_all_edges\": " << mc_all;
  }
  if (args.flag("--json")) std::cout << "{" << json.str() << "}\n";
  return 0;
}
