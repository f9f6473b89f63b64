// The loader: every candidate is logged, bad files are rejected with the reason, ids are unique.
#include "choreo/core/plugin_registry.h"

#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace choreo::core {
namespace {

using ::testing::HasSubstr;

const std::string kTestPlugins = CHOREO_TEST_PLUGIN_DIR;
const std::string kPlugins = CHOREO_BUILD_PLUGIN_DIR;

TEST(PluginRegistry, LoadsTheBuildsPluginsAndLogsEachFile) {
  PluginRegistry reg;
  reg.LoadSearchPath({kPlugins});
  EXPECT_TRUE(reg.Find("choreo.particles.spring_chain").ok());
  EXPECT_TRUE(reg.Find("choreo.integrators.rk4").ok());
  int loaded = 0;
  for (const LoadRecord& r : reg.load_log()) loaded += r.loaded;
  EXPECT_GE(loaded, 3);
}

TEST(PluginRegistry, RejectsAnAbiMismatchNamingBothVersions) {
  PluginRegistry reg;
  sdk::Status s = reg.LoadFile(kTestPlugins + "/abi_mismatch.so");
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("ABI version mismatch: plugin=999 host=" +
                                     std::to_string(CHOREO_ABI_VERSION)));
  ASSERT_FALSE(reg.load_log().empty());
  EXPECT_FALSE(reg.load_log().back().loaded);
}

TEST(PluginRegistry, RejectsALibraryWithoutEntryPoint) {
  PluginRegistry reg;
  sdk::Status s = reg.LoadFile(kTestPlugins + "/not_a_plugin.so");
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("not a Choreo plugin"));
}

TEST(PluginRegistry, RejectsAFileThatIsNotALibrary) {
  const std::string path = ::testing::TempDir() + "/text_file.so";
  std::ofstream(path) << "this is not an ELF file\n";
  PluginRegistry reg;
  sdk::Status s = reg.LoadFile(path);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("cannot be loaded"));
  EXPECT_THAT(s.message(), HasSubstr("text_file.so"));
}

TEST(PluginRegistry, UnknownIdSuggestsTheNearestAndListsRejectedFiles) {
  PluginRegistry reg;
  reg.LoadSearchPath({kPlugins, kTestPlugins + "/not_a_plugin.so"});
  auto f = reg.Find("choreo.particles.spring_chian");
  ASSERT_FALSE(f.ok());
  EXPECT_THAT(f.status().message(), HasSubstr("did you mean 'choreo.particles.spring_chain'?"));
  EXPECT_THAT(f.status().message(), HasSubstr("rejected: "));
}

TEST(PluginRegistry, BadBuildTagNamesTheDifferingBit) {
  static const ChoreoFactory* none = nullptr;
  ChoreoPluginDescriptor d{CHOREO_ABI_VERSION, sizeof(ChoreoPluginDescriptor),
                           CHOREO_BUILD_TAG ^ CHOREO_TAG_ASSERTS, "choreo_test.tag", "1.0.0", none, 0};
  sdk::Status s = PluginRegistry::CheckDescriptor(&d, "x.so");
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("asserts: plugin="));
}

TEST(PluginRegistry, SameFileTwiceIsANoOp) {
  PluginRegistry reg;
  EXPECT_TRUE(reg.LoadFile(kPlugins + "/particles.so").ok());
  EXPECT_TRUE(reg.LoadFile(kPlugins + "/particles.so").ok());
  EXPECT_EQ(reg.Factories().size(), 1u);
}

TEST(NearestName, SuggestsOnlyCloseNames) {
  EXPECT_EQ(NearestName("stifness", {"stiffness", "damping"}), "stiffness");
  EXPECT_EQ(NearestName("zzzzzz", {"stiffness", "damping"}), "");
}

}  // namespace
}  // namespace choreo::core
