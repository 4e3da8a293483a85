// The shipped config/*.yaml hold exactly the nodelets' parameters, at the defaults of their options.
#include <gtest/gtest.h>

#include "rescue_victim/mrf.h"
#include "rescue_victim/node_options.h"

TEST(NodeOptions, ShippedConfigsEqualTheDefaults) {
  const std::string dir = RESCUE_VICTIM_CONFIG_DIR;
  for (const auto& diff :
       {rescue_common::compareWithDefaults(dir + "/evidence_extractor.yaml",
                                           rescue_victim::evidenceExtractorParameters()),
        rescue_common::compareWithDefaults(dir + "/victim_detector.yaml", rescue_victim::victimDetectorParameters()),
        rescue_common::compareWithDefaults(dir + "/victim_registry.yaml", rescue_victim::victimRegistryParameters())}) {
    std::string all;
    for (const auto& d : diff) all += "\n  " + d;
    EXPECT_TRUE(diff.empty()) << all;
  }
}

TEST(NodeOptions, TheShippedModelLoads) {
  rescue_victim::MrfModel m;
  std::string error;
  ASSERT_TRUE(rescue_victim::loadModel(std::string(RESCUE_VICTIM_CONFIG_DIR) + "/victim_model.yaml", &m, &error))
      << error;
  EXPECT_EQ(m.vocabulary.size(), 9u);
  EXPECT_EQ(m.options.neighbours, 4);
  EXPECT_DOUBLE_EQ(m.options.max_distance, 0.6);
  EXPECT_GT(m.weights.node.cwiseAbs().sum(), 0.0);  // trained, not zeros
  EXPECT_FALSE(m.note.empty());
}
