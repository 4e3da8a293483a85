// Optimises a 2D g2o pose graph from its own initial guess and prints one JSON line:
//   optimize_g2o GRAPH.g2o [--method lm|gn] [--solver cholmod-auto|cholmod-supernodal|cholmod-simplicial|eigen] [--iterations N] [--output OUT.g2o]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "rescue_slam/pose_graph.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: optimize_g2o GRAPH.g2o [--method lm|gn] [--solver cholmod-auto|cholmod-supernodal|cholmod-simplicial|eigen] [--iterations N] [--init linear|none]\n"
                 "       [--damping marquardt|levenberg] [--lambda L] [--param local|global] [--output OUT.g2o]\n";
    return 2;
  }
  rescue_slam::PoseGraphOptimizerOptions o;
  std::string solver = "cholmod-auto", output;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--method") o.method = v == "gn" ? rescue_slam::PoseGraphOptimizerOptions::GAUSS_NEWTON
                                              : rescue_slam::PoseGraphOptimizerOptions::LEVENBERG_MARQUARDT;
    else if (k == "--solver") solver = v;
    else if (k == "--iterations") o.max_iterations = std::atoi(v.c_str());
    else if (k == "--output") output = v;
    else if (k == "--param") o.local_parametrisation = v != "global";
    else if (k == "--init") o.linear_initialization = v == "linear";
    else if (k == "--lambda") o.initial_lambda = std::atof(v.c_str());
    else if (k == "--damping") o.damping = v == "marquardt" ? rescue_slam::PoseGraphOptimizerOptions::MARQUARDT
                                                            : rescue_slam::PoseGraphOptimizerOptions::LEVENBERG;
    else { std::cerr << "optimize_g2o: unknown option " << k << "\n"; return 2; }
  }
  try {
    rescue_slam::PoseGraph2D g = rescue_slam::readG2oFile(argv[1]);
    const auto t0 = std::chrono::steady_clock::now();
    rescue_slam::PoseGraphOptimizer opt(o, solver == "eigen" ? rescue_slam::makeEigenLdltSolver()
                                           : solver == "cholmod-simplicial" ? rescue_slam::makeCholmodSimplicialSolver()
                                           : solver == "cholmod-supernodal" ? rescue_slam::makeCholmodSolver()
                                                                            : rescue_slam::makeCholmodAutoSolver());
    const rescue_slam::PoseGraphOptimizerResult r = opt.optimize(&g);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!output.empty()) {
      std::ofstream f(output);
      rescue_slam::writeG2o(g, f);
    }
    std::printf("{\"file\": \"%s\", \"vertices\": %zu, \"edges\": %zu, \"initial_chi2\": %.6f, \"final_chi2\": %.6f, "
                "\"iterations\": %d, \"accepted\": %d, \"time_s\": %.6f, \"message\": \"%s\"}\n",
                argv[1], g.vertices.size(), g.edges.size(), r.initial_chi2, r.final_chi2, r.iterations, r.accepted_steps,
                secs, r.message.c_str());
  } catch (const std::exception& e) {
    std::cerr << "optimize_g2o: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
