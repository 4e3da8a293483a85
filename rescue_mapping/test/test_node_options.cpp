// Each shipped config/*.yaml holds exactly the nodelet's parameters, at the defaults of its options struct.
#include <gtest/gtest.h>

#include "rescue_mapping/node_options.h"

namespace {
template <class O>
void expectFileEqualsDefaults(const std::string& file, const rescue_common::ParameterSet<O>& set) {
  const auto diff = rescue_common::compareWithDefaults(std::string(RESCUE_MAPPING_CONFIG_DIR) + "/" + file, set);
  std::string all;
  for (const auto& d : diff) all += "\n  " + d;
  EXPECT_TRUE(diff.empty()) << file << ":" << all;
}
}  // namespace

TEST(NodeOptions, ShippedConfigsEqualTheDefaults) {
  expectFileEqualsDefaults("elevation_mapper.yaml", rescue_mapping::elevationMapperParameters());
  expectFileEqualsDefaults("local_grid.yaml", rescue_mapping::localGridParameters());
  expectFileEqualsDefaults("global_grid.yaml", rescue_mapping::globalGridParameters());
  expectFileEqualsDefaults("octomap_builder.yaml", rescue_mapping::octomapBuilderParameters());
  expectFileEqualsDefaults("map_annotations.yaml", rescue_mapping::mapAnnotationsParameters());
}
