// Counts steps in an accelerometer recording with rescue_slam::StepDetector and prints one JSON line.
//   count_steps FILE.csv [--rate HZ] [--cutoff HZ] [--threshold K] [--min-interval S]
// CSV as the Oxford step-counter data: t_ns, ax, ay, az (m/s^2), steps_algo, steps_truth (cumulative), steps_hw.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "rescue_slam/step_detector.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: count_steps FILE.csv [--rate HZ] [--cutoff HZ] [--threshold K] [--min-interval S]\n";
    return 2;
  }
  rescue_slam::StepDetectorOptions o;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const double v = std::atof(argv[i + 1]);
    if (k == "--rate")
      o.sample_rate = v;
    else if (k == "--cutoff")
      o.cutoff = v;
    else if (k == "--threshold")
      o.threshold_factor = v;
    else if (k == "--min-interval")
      o.min_step_interval = v;
    else {
      std::cerr << "count_steps: unknown option " << k << "\n";
      return 2;
    }
  }
  std::ifstream f(argv[1]);
  if (!f) {
    std::cerr << "count_steps: cannot open " << argv[1] << "\n";
    return 1;
  }
  rescue_slam::StepDetector d(o);
  std::string line;
  long truth = -1, reference = -1, rows = 0, bad = 0;
  double t0 = -1, t = 0;
  while (std::getline(f, line)) {
    std::stringstream s(line);
    std::string cell;
    double v[7];
    int n = 0;
    while (n < 7 && std::getline(s, cell, ',')) {
      char* end = nullptr;
      v[n] = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str()) break;
      ++n;
    }
    if (n < 4) {
      ++bad;
      continue;
    }
    t = v[0] * 1e-9;
    if (t0 < 0) t0 = t;
    d.add(t, v[1], v[2], v[3]);
    if (n >= 6) truth = static_cast<long>(v[5]);
    if (n >= 5) reference = static_cast<long>(v[4]);  // the recording app's own step algorithm
    ++rows;
  }
  d.add(t + 10.0, 0, 0, 9.81);  // flush: confirm a last pending step
  const long counted = static_cast<long>(d.steps().size());
  std::printf(
      "{\"file\": \"%s\", \"samples\": %ld, \"bad_lines\": %ld, \"duration_s\": %.1f, \"steps\": %ld, \"truth\": %ld, "
      "\"reference_algo\": %ld}\n",
      argv[1], rows, bad, t - t0, counted, truth, reference);
  return 0;
}
