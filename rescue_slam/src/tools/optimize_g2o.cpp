// Optimises a 2D g2o pose graph from its own initial guess and prints one JSON line:
//   optimize_g2o GRAPH.g2o [--method lm|gn] [--solver
//   cholmod-ldlt|cholmod-auto|cholmod-supernodal|cholmod-simplicial|eigen] [--iterations N] [--output OUT.g2o]
// Exit status: 0 optimised, 1 the file or the graph is unusable (the line and the reason on stderr), 2 bad usage.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "rescue_slam/pose_graph.h"

namespace {

const char kUsage[] =
    "usage: optimize_g2o GRAPH.g2o [--method lm|gn] [--solver "
    "cholmod-ldlt|cholmod-auto|cholmod-supernodal|cholmod-simplicial|eigen]\n"
    "       [--iterations N] [--init linear|none] [--damping marquardt|levenberg] [--lambda L] [--param local|global]\n"
    "       [--output OUT.g2o] [--repeat N]\n";

int usage(const std::string& why) {
  std::cerr << "optimize_g2o: " << why << "\n" << kUsage;
  return 2;
}

bool number(const std::string& v, double* out) {
  char* end = nullptr;
  *out = std::strtod(v.c_str(), &end);
  return !v.empty() && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage("no graph given");
  rescue_slam::PoseGraphOptimizerOptions o;
  using O = rescue_slam::PoseGraphOptimizerOptions;
  std::string solver = "cholmod-ldlt", output;
  int repeat = 1;  // optimisations of fresh copies in this process; the fastest is reported (as the bench's peers)
  for (int i = 2; i < argc; i += 2) {
    const std::string k = argv[i];
    if (i + 1 >= argc) return usage("option " + k + " needs a value");
    const std::string v = argv[i + 1];
    double x = 0.0;
    if (k == "--method" && (v == "gn" || v == "lm"))
      o.method = v == "gn" ? O::GAUSS_NEWTON : O::LEVENBERG_MARQUARDT;
    else if (k == "--solver" && (v == "cholmod-ldlt" || v == "cholmod-auto" || v == "cholmod-supernodal" ||
                                 v == "cholmod-simplicial" || v == "eigen"))
      solver = v;
    else if (k == "--iterations" && number(v, &x) && x >= 1)
      o.max_iterations = static_cast<int>(x);
    else if (k == "--output")
      output = v;
    else if (k == "--repeat" && number(v, &x) && x >= 1)
      repeat = static_cast<int>(x);
    else if (k == "--param" && (v == "local" || v == "global"))
      o.local_parametrisation = v == "local";
    else if (k == "--init" && (v == "linear" || v == "none"))
      o.linear_initialization = v == "linear";
    else if (k == "--lambda" && number(v, &x) && x >= 0)
      o.initial_lambda = x;
    else if (k == "--damping" && (v == "marquardt" || v == "levenberg"))
      o.damping = v == "marquardt" ? O::MARQUARDT : O::LEVENBERG;
    else
      return usage("bad option or value: " + k + " " + v);
  }
  try {
    const rescue_slam::PoseGraph2D input = rescue_slam::readG2oFile(argv[1]);
    rescue_slam::PoseGraph2D g;
    rescue_slam::PoseGraphOptimizerResult r;
    double secs = 0.0;
    for (int k = 0; k < repeat; ++k) {
      g = input;
      const auto t0 = std::chrono::steady_clock::now();
      rescue_slam::PoseGraphOptimizer opt(o, solver == "eigen" ? rescue_slam::makeEigenLdltSolver()
                                             : solver == "cholmod-simplicial"
                                                 ? rescue_slam::makeCholmodSimplicialSolver()
                                             : solver == "cholmod-supernodal" ? rescue_slam::makeCholmodSolver()
                                             : solver == "cholmod-auto"       ? rescue_slam::makeCholmodAutoSolver()
                                                                              : rescue_slam::makeCholmodLdltSolver());
      r = opt.optimize(&g);
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (k == 0 || t < secs) secs = t;
    }
    if (!r.error.empty()) {
      std::cerr << "optimize_g2o: " << argv[1] << ": " << r.error << "\n";
      return 1;
    }
    if (!output.empty()) {
      std::ofstream f(output);
      rescue_slam::writeG2o(g, f);
      if (!f) {
        std::cerr << "optimize_g2o: cannot write " << output << "\n";
        return 1;
      }
    }
    std::printf(
        "{\"file\": \"%s\", \"vertices\": %zu, \"edges\": %zu, \"initial_chi2\": %.6f, \"final_chi2\": %.6f, "
        "\"iterations\": %d, \"accepted\": %d, \"time_s\": %.6f, \"message\": \"%s\"}\n",
        argv[1], g.vertices.size(), g.edges.size(), r.initial_chi2, r.final_chi2, r.iterations, r.accepted_steps, secs,
        r.message.c_str());
  } catch (const std::exception& e) {
    std::cerr << "optimize_g2o: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
