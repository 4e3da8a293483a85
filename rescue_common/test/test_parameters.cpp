// The typed parameter sets: values applied to their fields, each kind of refusal, all problems reported together,
// the comparison of a file with the defaults.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "rescue_common/parameters.h"

using rescue_common::ParameterError;
using rescue_common::ParameterSet;
using rescue_common::ParameterValue;

namespace {

struct Inner {
  double sigma = 0.04;  // m
  int scans = 20;
};
struct Options {
  Inner inner;
  double rate = 10.0;                 // Hz
  double tilt = 35.0 * M_PI / 180.0;  // rad, declared in degrees
  bool publish_tf = true;
  std::string mode = "continuous";
  std::vector<double> start{0.0, 0.0, 0.0};
  std::vector<std::string> agents;
};

ParameterSet<Options> parameters() {
  ParameterSet<Options> p("test_node");
  p.add("sigma", &Options::inner, &Inner::sigma).positive().unit("m");
  p.add("scans", &Options::inner, &Inner::scans).min(1);
  p.add("rate", &Options::rate).range(0.1, 100.0).unit("Hz");
  p.add("tilt_deg", &Options::tilt).range(0.0, 90.0).scale(M_PI / 180.0).unit("deg");
  p.add("publish_tf", &Options::publish_tf);
  p.add("mode", &Options::mode).oneOf({"continuous", "polled"});
  p.add("start", &Options::start).size(3);
  p.add("agents", &Options::agents);
  return p;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(Parameters, ValuesReachTheirFieldsWithTheirScale) {
  const Options o = parameters().apply({{"sigma", ParameterValue::of(0.1)},
                                        {"scans", ParameterValue::of(5)},
                                        {"rate", ParameterValue::of(20)},  // an int for a double
                                        {"tilt_deg", ParameterValue::of(45.0)},
                                        {"publish_tf", ParameterValue::of(false)},
                                        {"mode", ParameterValue::of("polled")},
                                        {"start", ParameterValue::of(std::vector<double>{1, 2, 3})},
                                        {"agents", ParameterValue::of(std::vector<std::string>{"zerg1"})}});
  EXPECT_DOUBLE_EQ(o.inner.sigma, 0.1);
  EXPECT_EQ(o.inner.scans, 5);
  EXPECT_DOUBLE_EQ(o.rate, 20.0);
  EXPECT_NEAR(o.tilt, M_PI / 4.0, 1e-15);
  EXPECT_FALSE(o.publish_tf);
  EXPECT_EQ(o.mode, "polled");
  EXPECT_EQ(o.start, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(o.agents, (std::vector<std::string>{"zerg1"}));
  // Untouched keys keep their defaults; get() gives the file's units back.
  const Options d = parameters().apply({});
  EXPECT_DOUBLE_EQ(d.inner.sigma, 0.04);
  EXPECT_NEAR(parameters().get(d, "tilt_deg").number, 35.0, 1e-12);
}

TEST(Parameters, EveryProblemIsReportedAndNothingApplied) {
  try {
    parameters().apply({{"sigam", ParameterValue::of(0.1)},                        // a typo
                        {"sigma", ParameterValue::of(-1.0)},                       // out of range
                        {"scans", ParameterValue::of(2.5)},                        // not an integer
                        {"rate", ParameterValue::of("fast")},                      // wrong type
                        {"mode", ParameterValue::of("sometimes")},                 // not a choice
                        {"start", ParameterValue::of(std::vector<double>{1, 2})},  // wrong size
                        {"tilt_deg", ParameterValue::of(std::nan(""))},            // not finite
                        {"publish_tf", ParameterValue::of(1)}});                   // an int is not a bool
    FAIL() << "bad parameters were accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.problems().size(), 8u) << e.what();
    const std::string m = e.what();
    EXPECT_NE(m.find("test_node: 8 bad parameters"), std::string::npos) << m;
    EXPECT_NE(m.find("unknown parameter 'sigam' (did you mean 'sigma'?)"), std::string::npos) << m;
    EXPECT_NE(m.find("'sigma' = -1: expected a number > 0 (m)"), std::string::npos) << m;
    EXPECT_NE(m.find("'rate' = \"fast\": expected a number in [0.1, 100] (Hz)"), std::string::npos) << m;
    EXPECT_NE(m.find("one of continuous, polled"), std::string::npos) << m;
    EXPECT_NE(m.find("a list of 3 numbers"), std::string::npos) << m;
  }
  // The same keys with the ignored set skip only what is named there.
  EXPECT_NO_THROW(parameters().apply({{"tf_prefix", ParameterValue::of("zerg1")}}, Options(), {"tf_prefix"}));
  EXPECT_THROW(parameters().apply({{"tf_prefix", ParameterValue::of("zerg1")}}), ParameterError);
}

TEST(Parameters, BoundsAreInclusiveUnlessOpen) {
  EXPECT_NO_THROW(parameters().apply({{"rate", ParameterValue::of(0.1)}}));
  EXPECT_NO_THROW(parameters().apply({{"rate", ParameterValue::of(100.0)}}));
  EXPECT_THROW(parameters().apply({{"rate", ParameterValue::of(100.001)}}), ParameterError);
  EXPECT_THROW(parameters().apply({{"sigma", ParameterValue::of(0.0)}}), ParameterError);  // positive: open at 0
  EXPECT_NO_THROW(parameters().apply({{"scans", ParameterValue::of(1)}}));
  EXPECT_THROW(parameters().apply({{"scans", ParameterValue::of(0)}}), ParameterError);
  // An empty list from the parameter server fits either list kind.
  EXPECT_NO_THROW(parameters().apply({{"agents", ParameterValue::of(std::vector<double>{})}}));
}

TEST(Parameters, DeclaringAKeyTwiceIsAProgrammingError) {
  ParameterSet<Options> p("twice");
  p.add("rate", &Options::rate);
  EXPECT_THROW(p.add("rate", &Options::rate), std::logic_error);
}

TEST(Parameters, AFileEqualToTheDefaultsHasNoDifferences) {
  const std::string good = write("good.yaml",
                                 "sigma: 0.04\nscans: 20\nrate: 10  # an int for a double\ntilt_deg: 35.0\n"
                                 "publish_tf: true\nmode: continuous\nstart: [0, 0, 0.0]\nagents: []\n");
  EXPECT_TRUE(rescue_common::compareWithDefaults(good, parameters()).empty());
  const std::string bad = write("bad.yaml",
                                "sigma: 0.05\nscans: 20\nrate: 10\ntilt_deg: 35.0\npublish_tf: yes\n"
                                "mode: continuous\nstart: [0, 0, 0]\nextra: 1\n");
  const auto diff = rescue_common::compareWithDefaults(bad, parameters());
  ASSERT_EQ(diff.size(), 4u);  // sigma differs, publish_tf is no bool, agents missing, extra unknown
  std::string all;
  for (const auto& d : diff) all += d + "\n";
  EXPECT_NE(all.find("'sigma' = 0.05 but the default is 0.04"), std::string::npos) << all;
  EXPECT_NE(all.find("'publish_tf'"), std::string::npos) << all;
  EXPECT_NE(all.find("'agents' is missing"), std::string::npos) << all;
  EXPECT_NE(all.find("'extra' is in the file but not a parameter"), std::string::npos) << all;
}

TEST(Parameters, NearestNameOnlyWhenClose) {
  EXPECT_EQ(rescue_common::nearestName("scan_timout", {"scan_timeout", "scan_mode"}), "scan_timeout");
  EXPECT_EQ(rescue_common::nearestName("xyz", {"scan_timeout", "scan_mode"}), "");
}
