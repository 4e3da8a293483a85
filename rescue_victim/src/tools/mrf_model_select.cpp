// Genetic model selection over the MRF's edge types (thesis 7.3.2, SPEC.md 6.5): each model (9 bits, one per edge
// type) is trained by max-margin learning and scored by 3-fold cross-validation, S = U - alpha C with U the
// area-based accuracy in % and C the mean inference time in ms ([A33]). The selected model is trained on all data
// and written as the detector's YAML.
//   mrf_model_select --data DIR [--out MODEL.yaml] [--seed 1] [--alpha 2] [--exhaustive [--seeds 20]] [--json]
// --exhaustive also scores all 512 models, then runs the GA with --seeds seeds over those scores: how many unique
// evaluations it needs to reach the exhaustive optimum (thesis: 60 +- 7), and whether the standard stopping rule
// (100 evaluations or 10 generations without improvement) ends there.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "tool_args.h"

using namespace rescue_victim;

int main(int argc, char** argv) {
  const ToolArgs args(
      argc, argv, {"--data", "--out", "--seed", "--alpha", "--seeds", "--C", "--cascade", "--max-planes", "--epsilon"},
      {"--exhaustive", "--json"},
      "mrf_model_select --data DIR [--out MODEL.yaml] [--seed 1] [--alpha 2] [--exhaustive [--seeds 20]] "
      "[--json]");
  if (!args.has("--data")) {
    std::cerr << "mrf_model_select: --data is required\n";
    return 2;
  }
  const std::vector<LabelledImage> data = loadDataOrExit(args.get("--data"), args.get("--cascade"));
  const EdgeVocabulary v = EdgeVocabulary::defaults();
  const double alpha = args.number("--alpha", 2.0);
  TrainOptions t;
  t.C = args.number("--C", t.C);
  t.max_iterations = static_cast<int>(args.number("--max-planes", t.max_iterations));
  t.epsilon = args.number("--epsilon", t.epsilon);
  std::map<uint32_t, CvResult> results;
  auto evaluate = [&](uint32_t mask) -> const CvResult& {
    auto it = results.find(mask);
    if (it == results.end())
      it = results.emplace(mask, crossValidate(data, v, mask, MrfOptions(), t, MapSolver::MINCUT)).first;
    return it->second;
  };
  auto score = [&](uint32_t mask) {
    const CvResult& r = evaluate(mask);
    return modelScore(r.area_accuracy_pct, r.inference_ms, alpha);
  };
  const uint32_t all = (1u << v.size()) - 1u;
  std::ostringstream json;
  json << std::fixed << std::setprecision(3);
  uint32_t selected = 0;
  if (args.flag("--exhaustive")) {
    uint32_t optimum = 0;
    double best = -1e300;
    for (uint32_t m = 0; m <= all; ++m) {
      const double s = score(m);
      if (s > best) best = s, optimum = m;
    }
    const int seeds = static_cast<int>(args.number("--seeds", 20));
    std::vector<double> to_opt;
    int found_standard = 0;
    for (int s = 1; s <= seeds; ++s) {
      GaOptions o;
      o.seed = static_cast<uint64_t>(s);
      o.max_evaluations = 512;
      o.patience = 100000;
      o.stop_when = [&](uint32_t m) { return m == optimum; };
      const GaResult r = geneticSelect(score, o);
      to_opt.push_back(r.best == optimum ? r.evaluations : 512);
      GaOptions standard;
      standard.seed = static_cast<uint64_t>(s);
      found_standard += geneticSelect(score, standard).best == optimum;
    }
    double mean = 0, var = 0;
    for (double e : to_opt) mean += e / to_opt.size();
    for (double e : to_opt) var += (e - mean) * (e - mean) / std::max<size_t>(1, to_opt.size() - 1);
    selected = optimum;
    std::cout << "exhaustive optimum over " << results.size() << " models: " << activeNames(v, optimum) << " (S "
              << best << ")\n";
    std::cout << "GA evaluations to reach it: " << mean << " +- " << std::sqrt(var) << " over " << seeds
              << " seeds (thesis 60 +- 7; exhaustive 512)\n";
    std::cout << "GA with the standard stop (100 evaluations / 10 stale generations) ends at the optimum in "
              << found_standard << " of " << seeds << " seeds\n";
    json << "\"evaluations_to_optimum\": " << mean << ", \"evaluations_to_optimum_sd\": " << std::sqrt(var)
         << ", \"exhaustive_optimum_found\": " << (found_standard * 2 >= seeds ? "true" : "false")
         << ", \"standard_ga_found_optimum_share\": " << double(found_standard) / seeds << ", ";
  } else {
    GaOptions o;
    o.seed = static_cast<uint64_t>(args.number("--seed", 1));
    const GaResult r = geneticSelect(score, o);
    selected = r.best;
    std::cout << "GA: " << r.evaluations << " models evaluated in " << r.generations << " generations, best after "
              << r.evaluations_to_best << ": " << activeNames(v, r.best) << " (S " << r.best_score << ")\n";
    json << "\"evaluations\": " << r.evaluations << ", ";
  }
  std::cout << std::fixed << std::setprecision(2);
  std::cout << "| Model | Edge types | Area accuracy % | Frame accuracy % | Inference ms/image | S = U - " << alpha
            << " C |\n|---|---|---|---|---|---|\n";
  const std::pair<const char*, uint32_t> rows[] = {{"selected", selected}, {"all edges", all}, {"no edges", 0u}};
  for (const auto& row : rows) {
    const CvResult& r = evaluate(row.second);
    std::cout << "| " << row.first << " | " << activeNames(v, row.second) << " | " << r.area_accuracy_pct << " | "
              << r.frame_accuracy_pct << " | " << std::setprecision(4) << r.inference_ms << std::setprecision(2)
              << " | " << modelScore(r.area_accuracy_pct, r.inference_ms, alpha) << " |\n";
    std::string key = row.first;
    for (char& c : key)
      if (c == ' ') c = '_';
    json << "\"" << key << "_accuracy_pct\": " << r.area_accuracy_pct << ", \"" << key << "_ms\": " << r.inference_ms
         << ", ";
  }
  json << "\"selected_edges\": \"" << activeNames(v, selected) << "\", \"images\": " << data.size();
  if (args.has("--out")) {
    TrainReport report;
    MrfModel m = trainModel(data, v, selected, MrfOptions(), t, &report);
    m.note = "mrf_model_select (GA" + std::string(args.flag("--exhaustive") ? ", checked exhaustively" : "") + ") on " +
             std::to_string(data.size()) + " images; weights by max-margin learning on all of them";
    std::ofstream(args.get("--out")) << modelToYaml(m);
    std::cout << "wrote " << args.get("--out") << "\n";
  }
  if (args.flag("--json")) std::cout << "{" << json.str() << "}\n";
  return 0;
}
