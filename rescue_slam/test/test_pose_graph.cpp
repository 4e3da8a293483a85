// Pose graph: g2o I/O, the edge error and its Jacobians, and the optimiser on graphs with known answers.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "rescue_slam/pose_graph.h"

using namespace rescue_slam;

namespace {

Eigen::Vector3d between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  return Eigen::Vector3d(c * dx + s * dy, -s * dx + c * dy,
                         std::atan2(std::sin(b.z() - a.z()), std::cos(b.z() - a.z())));
}

// A closed square loop of side 2 m with 4 poses per side; measurements exact, plus a loop closure.
PoseGraph2D square(double perturbation, unsigned seed) {
  std::vector<Eigen::Vector3d> truth;
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k < 4; ++k) {
      const double t = side * M_PI / 2, d = 0.5 * k;
      const Eigen::Vector2d corner[4] = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
      truth.emplace_back(corner[side].x() + d * std::cos(t), corner[side].y() + d * std::sin(t),
                         std::atan2(std::sin(t), std::cos(t)));
    }
  PoseGraph2D g;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, perturbation);
  for (size_t i = 0; i < truth.size(); ++i)
    g.vertices[static_cast<int>(i)] =
        truth[i] + (i ? Eigen::Vector3d(n(rng), n(rng), n(rng)) : Eigen::Vector3d::Zero());
  for (size_t i = 0; i < truth.size(); ++i) {
    const size_t j = (i + 1) % truth.size();  // the last edge closes the loop
    PoseGraphEdge e;
    e.from = static_cast<int>(i);
    e.to = static_cast<int>(j);
    e.measurement = between(truth[i], truth[j]);
    e.information = Eigen::Vector3d(100, 100, 400).asDiagonal();
    g.edges.push_back(e);
  }
  return g;
}

}  // namespace

TEST(EdgeError, ZeroForConsistentPosesAndWrapped) {
  const Eigen::Vector3d a(1.0, 2.0, 3.0), b(-0.5, 0.7, -2.9);
  EXPECT_LT(edgeError(a, b, between(a, b)).norm(), 1e-12);
  const Eigen::Vector3d e = edgeError(a, b, between(a, b) + Eigen::Vector3d(0, 0, 2 * M_PI));
  EXPECT_NEAR(e.z(), 0.0, 1e-12);
}

TEST(EdgeError, JacobiansMatchNumericDifferentiation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d xi(u(rng), u(rng), u(rng)), xj(u(rng), u(rng), u(rng)), z(u(rng), u(rng), u(rng));
    Eigen::Matrix3d ji, jj;
    edgeJacobians(xi, xj, z, &ji, &jj);
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[k] = h;
      Eigen::Vector3d ni = (edgeError(xi + d, xj, z) - edgeError(xi - d, xj, z)) / (2 * h);
      Eigen::Vector3d nj = (edgeError(xi, xj + d, z) - edgeError(xi, xj - d, z)) / (2 * h);
      EXPECT_TRUE(ni.isApprox(ji.col(k), 1e-6) || (ni - ji.col(k)).norm() < 1e-7) << "i col " << k << "\n"
                                                                                  << ni << "\n"
                                                                                  << ji.col(k);
      EXPECT_TRUE(nj.isApprox(jj.col(k), 1e-6) || (nj - jj.col(k)).norm() < 1e-7) << "j col " << k;
    }
  }
}

TEST(G2o, RoundTripAndErrors) {
  PoseGraph2D g = square(0.1, 1);
  g.edges[3].information(0, 1) = g.edges[3].information(1, 0) = 7.5;
  std::stringstream s;
  writeG2o(g, s);
  const PoseGraph2D back = readG2o(s);
  ASSERT_EQ(back.vertices.size(), g.vertices.size());
  ASSERT_EQ(back.edges.size(), g.edges.size());
  for (const auto& v : g.vertices) EXPECT_EQ(back.vertices.at(v.first), v.second);
  for (size_t k = 0; k < g.edges.size(); ++k) {
    EXPECT_EQ(back.edges[k].measurement, g.edges[k].measurement);
    EXPECT_EQ(back.edges[k].information, g.edges[k].information);
  }
  EXPECT_DOUBLE_EQ(chi2(back), chi2(g));
  std::stringstream bad("VERTEX_SE2 0 0 0 0\n# comment\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n");
  EXPECT_THROW(readG2o(bad), std::runtime_error);  // vertex 1 unknown
  std::stringstream bad2("VERTEX_SE2 0 0 zero 0\n");
  try {
    readG2o(bad2);
    FAIL();
  } catch (const std::runtime_error& e) { EXPECT_NE(std::string(e.what()).find("line 1"), std::string::npos); }
}

namespace {

// The message readG2o throws for `text`, or "" if it reads.
std::string readError(const std::string& text) {
  std::stringstream s(text);
  try {
    readG2o(s);
  } catch (const std::runtime_error& e) { return e.what(); }
  return "";
}

::testing::AssertionResult mentions(const std::string& message, const std::string& a, const std::string& b) {
  if (message.find(a) != std::string::npos && message.find(b) != std::string::npos)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << message << "\" should name \"" << a << "\" and \"" << b << "\"";
}

const char kTwo[] = "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n";

}  // namespace

TEST(G2o, BadFilesAreRefusedWithTheLineAndTheReason) {
  EXPECT_EQ(readError(std::string(kTwo) + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"), "") << "a good file";
  // An information matrix with a negative eigenvalue (I11 = -1), one that is only semi-definite (I33 = 0).
  EXPECT_TRUE(
      mentions(readError(std::string(kTwo) + "EDGE_SE2 0 1 1 0 0 -1 0 0 1 0 1\n"), "line 3", "not positive definite"));
  EXPECT_TRUE(
      mentions(readError(std::string(kTwo) + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 0\n"), "line 3", "not positive definite"));
  EXPECT_TRUE(mentions(readError(std::string(kTwo) + "EDGE_SE2 1 1 1 0 0 1 0 0 1 0 1\n"), "line 3", "to itself"));
  EXPECT_TRUE(mentions(readError(std::string(kTwo) + "VERTEX_SE2 1 5 5 0\n"), "line 3", "given twice"));
  EXPECT_TRUE(mentions(readError(std::string(kTwo) + "FIX 7\n"), "line 3", "unknown vertex 7"));
  EXPECT_TRUE(mentions(readError(std::string(kTwo) + "VERTEX_XY 2 1 1\n"), "line 3", "unsupported record VERTEX_XY"));
  EXPECT_TRUE(mentions(readError("VERTEX_SE2 0 nan 0 0\n"), "line 1", "VERTEX_SE2"));
  // A binary file (gzip's magic and a NUL), and a text file that is no pose graph.
  EXPECT_TRUE(mentions(readError(std::string("\x1f\x8b\x08\0\0\0\0\0", 8) + "\n"), "line 1", "binary"));
  EXPECT_TRUE(mentions(readError("# only a comment\n\n"), "no VERTEX_SE2", "not a 2D g2o pose graph"));
}

TEST(Optimizer, AVertexWithoutEdgesIsAnErrorAndNothingMoves) {
  PoseGraph2D g = square(0.1, 3);
  g.vertices[99] = Eigen::Vector3d(5.0, 5.0, 0.0);  // read from the file, but no edge names it
  const PoseGraph2D before = g;
  const auto problems = poseGraphProblems(g);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_TRUE(mentions(problems[0], "1 vertices (99)", "undetermined"));
  const auto r = PoseGraphOptimizer().optimize(&g);
  EXPECT_TRUE(mentions(r.error, "99", "not connected"));
  EXPECT_FALSE(r.converged);
  for (const auto& v : before.vertices) EXPECT_EQ(g.vertices.at(v.first), v.second);
  // Two chains, each anchored by a fixed vertex, are fine; one without an anchor is not.
  PoseGraph2D two = square(0.0, 4);
  two.vertices[100] = Eigen::Vector3d(9, 0, 0);
  two.vertices[101] = Eigen::Vector3d(10, 0, 0);
  PoseGraphEdge e;
  e.from = 100;
  e.to = 101;
  e.measurement = Eigen::Vector3d(1, 0, 0);
  two.edges.push_back(e);
  EXPECT_EQ(poseGraphProblems(two).size(), 1u);
  two.fixed = {0, 100};
  EXPECT_TRUE(poseGraphProblems(two).empty());
  EXPECT_TRUE(PoseGraphOptimizer().optimize(&two).error.empty());
  // A matrix that is not positive definite set in code (not read from a file) is caught too.
  two.edges.back().information(2, 2) = -1.0;
  EXPECT_TRUE(mentions(PoseGraphOptimizer().optimize(&two).error, "100 -> 101", "not positive definite"));
}

#ifdef OPTIMIZE_G2O_TOOL
// The command-line tool: exit 1 with the file, the line and the reason; 0 and a result for a good graph.
TEST(OptimizeG2oTool, ExitsNonZeroWithTheReasonOnBadInput) {
  const std::string dir = ::testing::TempDir();
  auto run = [&](const std::string& name, const std::string& text, std::string* err) {
    const std::string in = dir + name, log = dir + name + ".err";
    {
      std::ofstream f(in, std::ios::binary);
      f << text;
    }
    const int status = std::system(
        (std::string(OPTIMIZE_G2O_TOOL) + " " + in + " --output " + in + ".out > /dev/null 2> " + log).c_str());
    std::ifstream l(log);
    err->assign(std::istreambuf_iterator<char>(l), std::istreambuf_iterator<char>());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  std::string err;
  EXPECT_EQ(run("good.g2o", std::string(kTwo) + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n", &err), 0) << err;
  EXPECT_EQ(run("not_pd.g2o", std::string(kTwo) + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 -2\n", &err), 1);
  EXPECT_TRUE(mentions(err, "not_pd.g2o: g2o line 3", "not positive definite"));
  EXPECT_EQ(run("loose.g2o", std::string(kTwo) + "VERTEX_SE2 2 3 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n", &err), 1);
  EXPECT_TRUE(mentions(err, "loose.g2o", "1 vertices (2) are not connected"));
  EXPECT_EQ(run("binary.g2o", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16), &err), 1);
  EXPECT_TRUE(mentions(err, "binary.g2o: g2o line", "binary data"));
  EXPECT_EQ(run("empty.g2o", "", &err), 1);
  EXPECT_TRUE(mentions(err, "empty.g2o", "no VERTEX_SE2"));
}
#endif

TEST(Optimizer, RecoversAConsistentSquareLoop) {
  for (auto method : {PoseGraphOptimizerOptions::GAUSS_NEWTON, PoseGraphOptimizerOptions::LEVENBERG_MARQUARDT}) {
    PoseGraph2D g = square(0.3, 7);
    const PoseGraph2D truth = square(0.0, 7);
    PoseGraphOptimizerOptions o;
    o.method = method;
    PoseGraphOptimizer opt(o);
    const auto r = opt.optimize(&g);
    EXPECT_GT(r.initial_chi2, 10.0);
    EXPECT_LT(r.final_chi2, 1e-12) << r.message;
    for (const auto& v : truth.vertices) EXPECT_LT((g.vertices.at(v.first) - v.second).norm(), 1e-6) << v.first;
  }
}

TEST(Optimizer, InconsistentLoopSpreadsTheErrorByInformation) {
  // Two poses, two parallel edges that disagree: the optimum is the information-weighted mean (linear in x).
  PoseGraph2D g;
  g.vertices[0] = Eigen::Vector3d::Zero();
  g.vertices[1] = Eigen::Vector3d(0.5, 0.0, 0.0);
  PoseGraphEdge a, b;
  a.from = b.from = 0;
  a.to = b.to = 1;
  a.measurement = Eigen::Vector3d(1.0, 0, 0);
  b.measurement = Eigen::Vector3d(2.0, 0, 0);
  a.information = Eigen::Vector3d(3, 3, 3).asDiagonal();
  b.information = Eigen::Vector3d(1, 1, 1).asDiagonal();
  g.edges = {a, b};
  PoseGraphOptimizer opt;
  const auto r = opt.optimize(&g);
  EXPECT_NEAR(g.vertices[1].x(), (3 * 1.0 + 1 * 2.0) / 4.0, 1e-9);
  EXPECT_NEAR(r.final_chi2, 3 * 0.25 * 0.25 + 1 * 0.75 * 0.75, 1e-9);
}

TEST(Optimizer, CholmodAndEigenAgree) {
  PoseGraph2D a = square(0.2, 11), b = a;
  a.edges[5].measurement.x() += 0.2;  // make it inconsistent so the optimum is not trivial
  b.edges[5].measurement.x() += 0.2;
  PoseGraphOptimizer(PoseGraphOptimizerOptions(), makeCholmodSolver()).optimize(&a);
  PoseGraphOptimizer(PoseGraphOptimizerOptions(), makeEigenLdltSolver()).optimize(&b);
  for (const auto& v : a.vertices) EXPECT_LT((b.vertices.at(v.first) - v.second).norm(), 1e-8);
  EXPECT_NEAR(chi2(a), chi2(b), 1e-9);
}

TEST(LinearInitialization, ExactForConsistentMeasurementsWithZeroAngles) {
  // With every orientation zero the problem is linear: the linear solution is the optimum (thesis eq 4.24).
  PoseGraph2D g;
  const Eigen::Vector3d truth[4] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (int i = 0; i < 4; ++i) g.vertices[i] = Eigen::Vector3d(5.0 * i, -3.0 * i, 0.0);  // a bad guess; 0 is the gauge
  for (int i = 0; i < 4; ++i) {
    PoseGraphEdge e;
    e.from = i;
    e.to = (i + 1) % 4;
    e.measurement = truth[e.to] - truth[e.from];
    g.edges.push_back(e);
  }
  ASSERT_TRUE(linearInitialization(&g));
  for (int i = 0; i < 4; ++i) EXPECT_LT((g.vertices[i] - truth[i]).norm(), 1e-9) << i;
  EXPECT_LT(chi2(g), 1e-18);
  PoseGraphOptimizer opt;  // and the non-linear iteration has nothing left to do
  EXPECT_LT(opt.optimize(&g).final_chi2, 1e-18);
}

TEST(LinearInitialization, EscapesAGuessWhoseHeadingsWrapTheWrongWay) {
  // A loop of 8 poses on a circle; the guess has every heading off by up to 170 degrees, so reading the wraps off the
  // guess would be wrong. The spanning-tree wraps are right and the optimiser reaches chi2 = 0.
  PoseGraph2D g = square(0.0, 1);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (auto& v : g.vertices)
    if (v.first != 0) v.second += Eigen::Vector3d(u(rng), u(rng), u(rng));
  PoseGraph2D plain = g;
  PoseGraphOptimizerOptions no_init;
  no_init.linear_initialization = false;
  const auto r_plain = PoseGraphOptimizer(no_init).optimize(&plain);
  const auto r = PoseGraphOptimizer().optimize(&g);
  EXPECT_LT(r.final_chi2, 1e-10);
  EXPECT_LE(r.final_chi2, r_plain.final_chi2 + 1e-12);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

TEST(SparseSpdSolver, EachSolvesAnSpdSystemAndRefusesAnIndefiniteOne) {
  // Upper triangles: [[4, 1], [1, 3]] (SPD) and [[1, 2], [2, 1]] (eigenvalues 3 and -1).
  auto upper = [](double a, double b, double c) {
    Eigen::SparseMatrix<double> m(2, 2);
    m.insert(0, 0) = a;
    m.insert(0, 1) = b;
    m.insert(1, 1) = c;
    m.makeCompressed();
    return m;
  };
  const Eigen::Vector2d rhs(1.0, 2.0);
  for (auto make : {makeCholmodLdltSolver, makeCholmodAutoSolver, makeCholmodSolver, makeCholmodSimplicialSolver,
                    makeEigenLdltSolver}) {
    auto s = make();
    Eigen::VectorXd x;
    ASSERT_TRUE(s->solve(upper(4, 1, 3), rhs, &x)) << s->name();
    EXPECT_NEAR(x[0], 1.0 / 11.0, 1e-12) << s->name();  // [[4,1],[1,3]]^-1 (1, 2) = (1, 7) / 11
    EXPECT_NEAR(x[1], 7.0 / 11.0, 1e-12) << s->name();
    auto t = make();
    EXPECT_FALSE(t->solve(upper(1, 2, 1), rhs, &x)) << s->name() << " took an indefinite matrix";
  }
}

// The Huber kernel: quadratic up to the width, linear beyond with matching value and slope; an outlier edge between
// two free vertices pulls them only as far as its linear cost allows.
TEST(PoseGraph, HuberCostAndARobustOutlier) {
  EXPECT_DOUBLE_EQ(rescue_slam::robustCost(4.0, 0.0), 4.0);
  EXPECT_DOUBLE_EQ(rescue_slam::robustCost(0.25, 1.0), 0.25);
  EXPECT_DOUBLE_EQ(rescue_slam::robustCost(9.0, 1.0), 2.0 * 3.0 - 1.0);  // 2 w sqrt(chi2) - w^2
  // Vertex 0 fixed; an edge of information 10 says vertex 1 is at x = 1, an outlier edge of information 1 says 11.
  // Least squares: x = (10 * 1 + 11) / 11 = 1.909. Huber (width 1): the outlier's gradient is capped at 1 beyond
  // the width, so 10 (x - 1) = 1: x = 1.1.
  for (double width : {0.0, 1.0}) {
    rescue_slam::PoseGraph2D g;
    g.vertices[0] = Eigen::Vector3d::Zero();
    g.vertices[1] = Eigen::Vector3d(1.0, 0.0, 0.0);
    rescue_slam::PoseGraphEdge good, outlier;
    good.from = outlier.from = 0;
    good.to = outlier.to = 1;
    good.measurement = Eigen::Vector3d(1.0, 0.0, 0.0);
    good.information = 10.0 * Eigen::Matrix3d::Identity();
    outlier.measurement = Eigen::Vector3d(11.0, 0.0, 0.0);
    outlier.information = Eigen::Matrix3d::Identity();
    outlier.huber_width = width;
    g.edges = {good, outlier};
    rescue_slam::PoseGraphOptimizerOptions o;
    o.linear_initialization = false;
    rescue_slam::PoseGraphOptimizer opt(o);
    const auto r = opt.optimize(&g);
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_NEAR(g.vertices[1].x(), width > 0 ? 1.1 : 21.0 / 11.0, 1e-4) << "width " << width;
  }
}
