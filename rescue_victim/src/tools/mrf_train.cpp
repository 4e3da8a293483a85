// Max-margin weights of an MRF with the given edge types on a labelled data set (SPEC.md 6.5), written as a model
// YAML for the detector. Prints the 3-fold cross-validated accuracy first.
//   mrf_train --data DIR --edges heat-skin,heat-face|all|none --out MODEL.yaml [--C 50] [--cascade XML]
#include <chrono>
#include <fstream>
#include <iostream>

#include "tool_args.h"

using namespace rescue_victim;

int main(int argc, char** argv) {
  const ToolArgs args(argc, argv, {"--data", "--edges", "--out", "--C", "--cascade", "--max-planes", "--epsilon"}, {},
                      "mrf_train --data DIR --edges LIST --out MODEL.yaml [--C 50] [--cascade XML]");
  if (!args.has("--data") || !args.has("--out")) {
    std::cerr << "mrf_train: --data and --out are required\n";
    return 2;
  }
  const std::vector<LabelledImage> data = loadDataOrExit(args.get("--data"), args.get("--cascade"));
  const EdgeVocabulary v = EdgeVocabulary::defaults();
  const uint32_t active = edgeMaskOrExit(v, args.get("--edges", "all"));
  TrainOptions t;
  t.C = args.number("--C", t.C);
  t.max_iterations = static_cast<int>(args.number("--max-planes", t.max_iterations));
  t.epsilon = args.number("--epsilon", t.epsilon);
  const auto t0 = std::chrono::steady_clock::now();
  const CvResult cv = crossValidate(data, v, active, MrfOptions(), t, MapSolver::MINCUT);
  std::cout << "edges " << activeNames(v, active) << ": 3-fold area accuracy " << cv.area_accuracy_pct
            << " %, frame accuracy " << cv.frame_accuracy_pct << " %, inference " << cv.inference_ms << " ms/image ("
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s)\n";
  TrainReport report;
  MrfModel m = trainModel(data, v, active, MrfOptions(), t, &report);
  m.note = "mrf_train on " + args.get("--data") + " (" + std::to_string(data.size()) + " images), C " +
           std::to_string(t.C) + ", " + std::to_string(report.iterations) + " cutting planes";
  std::ofstream(args.get("--out")) << modelToYaml(m);
  std::cout << "wrote " << args.get("--out") << (report.converged ? "" : " (cutting planes did not converge)") << "\n";
  return 0;
}
