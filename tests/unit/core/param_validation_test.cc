// Scene value parsing and schema validation: every problem reported, each naming the parameter,
// the bad value and what is allowed.
#include "choreo/core/param_validation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "choreo/sdk/plugin.h"

namespace choreo::core {
namespace {

using ::testing::HasSubstr;

constexpr sdk::ParamSpec kSchema[] = {
    sdk::Real("stiffness", "N/m", 4.0, {1e-9, 1e6}, "Spring constant."),
    sdk::Int("segments", 15, {2, 256}, "Segments."),
    sdk::Enum("gait", "undulation", "undulation|rectilinear|concertina", "Gait."),
    sdk::Vec3("gravity", "m/s^2", "(0, 0, -9.81)", {-100, 100}, "Gravity."),
    sdk::Bool("verbose", false, "Talk."),
    sdk::RealList("pinned", "1", "[]", {0, 100}, "Pinned."),
    sdk::ObjectParam("target", "simulator", "Target.", true),
};
constexpr uint32_t kCount = sizeof(kSchema) / sizeof(kSchema[0]);

TEST(ParseValueText, ReadsEveryValueForm) {
  EXPECT_EQ(std::get<int64_t>(ParseValueText("4").value()), 4);
  EXPECT_EQ(std::get<double>(ParseValueText("1e-3").value()), 1e-3);
  EXPECT_EQ(std::get<bool>(ParseValueText("True").value()), true);
  EXPECT_EQ(std::get<glm::dvec3>(ParseValueText("(0, 0, -9.81)").value()).z, -9.81);
  EXPECT_EQ(std::get<std::vector<double>>(ParseValueText("[1, 2]").value()).size(), 2u);
  EXPECT_EQ(std::get<std::vector<glm::dvec3>>(ParseValueText("[(0,0,1), (1,0,0)]").value()).size(), 2u);
  EXPECT_EQ(std::get<sdk::ObjectRef>(ParseValueText("@chain").value()).name, "chain");
  EXPECT_EQ(std::get<std::string>(ParseValueText("'pyramid'").value()), "pyramid");
  EXPECT_FALSE(ParseValueText("(1, 2").ok());
  EXPECT_FALSE(ParseValueText("[1, x]").ok());
}

TEST(ValidateParams, FillsDefaultsWhenNothingIsGiven) {
  std::vector<std::string> problems;
  sdk::Params p = ValidateParams(kSchema, kCount, {}, problems);
  EXPECT_TRUE(problems.empty());
  EXPECT_EQ(p.Real("stiffness"), 4.0);
  EXPECT_EQ(p.Int("segments"), 15);
  EXPECT_EQ(p.String("gait"), "undulation");
  EXPECT_EQ(p.Vec3("gravity").z, -9.81);
  EXPECT_TRUE(p.Object("target").name.empty());
}

TEST(ValidateParams, ReportsEveryProblemAtOnce) {
  std::vector<std::string> problems;
  std::map<std::string, sdk::Value> raw = {
      {"stiffness", -4.0},                          // out of range
      {"segmnts", int64_t{3}},                      // typo
      {"gait", std::string("undulaton")},           // bad choice, near a valid one
      {"verbose", int64_t{1}},                      // wrong type
      {"gravity", std::vector<double>{0, 0}},       // wrong length
      {"pinned", std::vector<double>{1, 200}},      // element out of range
  };
  (void)ValidateParams(kSchema, kCount, raw, problems);
  ASSERT_EQ(problems.size(), 6u);
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  EXPECT_THAT(all, HasSubstr("parameter 'stiffness' = -4 is out of range [1e-09, 1000000] (unit N/m)"));
  EXPECT_THAT(all, HasSubstr("unknown parameter 'segmnts'; did you mean 'segments'?"));
  EXPECT_THAT(all, HasSubstr("parameter 'gait' = 'undulaton' is not one of undulation|rectilinear|concertina; did you mean 'undulation'?"));
  EXPECT_THAT(all, HasSubstr("parameter 'verbose' = 1 has the wrong type: expected True or False, got int"));
  EXPECT_THAT(all, HasSubstr("parameter 'gravity'"));
  EXPECT_THAT(all, HasSubstr("component 1 = 200 is out of range [0, 100]"));
}

TEST(ValidateValue, ConvertsIntegersWhereRealsAreExpected) {
  auto v = ValidateValue(kSchema[0], sdk::Value{int64_t{7}});
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(std::get<double>(v.value()), 7.0);
  // but not a fractional real where an integer is expected
  EXPECT_FALSE(ValidateValue(kSchema[1], sdk::Value{2.5}).ok());
  EXPECT_TRUE(ValidateValue(kSchema[1], sdk::Value{3.0}).ok());
}

TEST(ValidateValue, BoundsAreInclusiveAndNanIsRejected) {
  EXPECT_TRUE(ValidateValue(kSchema[0], sdk::Value{1e-9}).ok());
  EXPECT_TRUE(ValidateValue(kSchema[0], sdk::Value{1e6}).ok());
  EXPECT_FALSE(ValidateValue(kSchema[0], sdk::Value{1e6 * (1 + 1e-12)}).ok());
  EXPECT_FALSE(ValidateValue(kSchema[0], sdk::Value{std::nan("")}).ok());
}

TEST(ParseKeyValues, SplitsOnSpacesOutsideBrackets) {
  auto kv = ParseKeyValues("target=@chain force=(0.1, 0, 0) masses=4");
  ASSERT_TRUE(kv.ok()) << kv.status().message();
  EXPECT_EQ(kv.value().size(), 3u);
  EXPECT_EQ(std::get<glm::dvec3>(kv.value().at("force")).x, 0.1);
}

}  // namespace
}  // namespace choreo::core
