// Runs the Zerg wheel odometry over a slip_dataset CSV twice -- plain (mean wheel travel, sigma_d everywhere) and
// slip-sensitive (the decision tree of MODEL) -- and writes one CSV line per encoder sample with the classifier's
// decisions and both estimates against the truth (bench/slip_detection turns it into Table 3.1 and Fig 3.8).
//   slip_odometry_eval DATA.csv MODEL.yaml OUT.csv
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "rescue_slam/dead_reckoning.h"
#include "rescue_slam/slip_classifier.h"
#include "rescue_slam/wheel_odometry.h"

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: slip_odometry_eval DATA.csv MODEL.yaml OUT.csv\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::cerr << "slip_odometry_eval: cannot open " << argv[1] << "\n";
    return 1;
  }
  rescue_slam::DecisionTree tree;
  try {
    tree = rescue_slam::DecisionTree::loadYaml(argv[2]);
  } catch (const std::exception& e) {
    std::cerr << "slip_odometry_eval: " << e.what() << "\n";
    return 1;
  }
  std::ofstream out(argv[3]);
  out << "run,situation,t,label,raw,slip,truth_x,truth_y,truth_distance,plain_x,plain_y,plain_var,slip_x,slip_y,slip_"
         "var\n";
  std::string line;
  std::getline(in, line);
  const auto header = split(line);
  auto col = [&](const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    std::cerr << "slip_odometry_eval: no column " << name << "\n";
    std::exit(1);
  };
  const int c_run = col("run"), c_sit = col("situation"), c_t = col("t"), c_tpm = col("ticks_per_meter"),
            c_yaw = col("imu_yaw"), c_slipping = col("slipping"), c_x = col("truth_x"), c_y = col("truth_y"),
            c_th = col("truth_yaw"), c_tick = col("ticks_lf");
  std::string run = "";
  std::unique_ptr<rescue_slam::WheelOdometry> plain, sensitive;
  std::shared_ptr<rescue_slam::SlipClassifier> classifier;
  rescue_slam::KalmanDeadReckoning dr_plain, dr_slip;
  double dist = 0, px = 0, py = 0;
  while (std::getline(in, line)) {
    const auto f = split(line);
    if (f.size() < header.size()) continue;
    const double t = std::stod(f[c_t]), x = std::stod(f[c_x]), y = std::stod(f[c_y]), th = std::stod(f[c_th]);
    if (f[c_run] != run) {
      run = f[c_run];
      plain.reset(new rescue_slam::WheelOdometry);
      sensitive.reset(new rescue_slam::WheelOdometry);
      classifier = std::make_shared<rescue_slam::SlipClassifier>(tree);
      sensitive->setSlipClassifier(classifier);
      dr_plain.reset(rescue_slam::Pose2D{x, y, th}, Eigen::Matrix3d::Zero());
      dr_slip.reset(rescue_slam::Pose2D{x, y, th}, Eigen::Matrix3d::Zero());
      dist = 0, px = x, py = y;
    }
    dist += std::hypot(x - px, y - py);
    px = x, py = y;
    // The IMU yaw as the simulator wrote it with the sample; the odometry reads it at the encoder stamp.
    plain->imuYaw(t, std::stod(f[c_yaw]));
    sensitive->imuYaw(t, std::stod(f[c_yaw]));
    std::array<int32_t, 4> ticks;
    for (int w = 0; w < 4; ++w) ticks[w] = std::stoi(f[c_tick + w]);
    const double tpm = std::stod(f[c_tpm]);
    rescue_slam::WheelIncrement a, b;
    const bool ok_a = plain->encoders(t, ticks, tpm, &a) == rescue_slam::WheelOdometry::Result::OK;
    const bool ok_b = sensitive->encoders(t, ticks, tpm, &b) == rescue_slam::WheelOdometry::Result::OK;
    if (ok_a) dr_plain.predict(a.d, a.alpha, a.covariance);
    if (ok_b) dr_slip.predict(b.d, b.alpha, b.covariance);
    const int label = f[c_slipping] == "1";  // the simulator's ground truth (the wheels' distance off by > 5 %)
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s,%s,%.3f,%d,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.6f,%.4f,%.4f,%.6f\n", run.c_str(),
                  f[c_sit].c_str(), t, label, classifier->rawDecision() ? 1 : 0, ok_b && b.slip ? 1 : 0, x, y, dist,
                  dr_plain.pose().x, dr_plain.pose().y, dr_plain.covariance()(0, 0) + dr_plain.covariance()(1, 1),
                  dr_slip.pose().x, dr_slip.pose().y, dr_slip.covariance()(0, 0) + dr_slip.covariance()(1, 1));
    out << buf;
  }
  return 0;
}
