// sdk::Params accessors, FormatValue and the constexpr schema helpers.
#include "choreo/sdk/params.h"

#include <gtest/gtest.h>

#include "choreo/sdk/plugin.h"
#include "choreo/sdk/version.h"

namespace choreo::sdk {
namespace {

TEST(FormatValue, WritesValuesAsAScene) {
  EXPECT_EQ(FormatValue(Value{-4.0}), "-4");
  EXPECT_EQ(FormatValue(Value{0.1}), "0.1");
  EXPECT_EQ(FormatValue(Value{1e-9}), "1e-09");
  EXPECT_EQ(FormatValue(Value{glm::dvec3(0, 0, -9.81)}), "(0, 0, -9.81)");
  EXPECT_EQ(FormatValue(Value{std::string("pyramid")}), "'pyramid'");
  EXPECT_EQ(FormatValue(Value{std::vector<double>{1, 2.5}}), "[1, 2.5]");
  EXPECT_EQ(FormatValue(Value{true}), "True");
}

TEST(SchemaHelpers, FillTheCStructAsDocumented) {
  constexpr ParamSpec r = Real("stiffness", "N/m", 4.0, {1e-9, 1e6}, "Spring constant.", CHOREO_PARAM_LIVE);
  static_assert(r.type == CHOREO_PARAM_REAL);
  EXPECT_EQ(r.default_number, 4.0);
  EXPECT_TRUE(r.flags & CHOREO_PARAM_LIVE);
  EXPECT_TRUE(r.flags & CHOREO_PARAM_NUMERIC_DEFAULT);
  EXPECT_FALSE(r.flags & CHOREO_PARAM_REQUIRED);
  constexpr ParamSpec o = ObjectParam("target", "simulator", "What to drive.");
  EXPECT_TRUE(o.flags & CHOREO_PARAM_REQUIRED);
  constexpr ParamSpec e = Enum("gait", "undulation", "undulation|rectilinear", "Gait.");
  EXPECT_STREQ(e.default_text, "undulation");
}

TEST(Params, TypedAccessorsReturnWhatWasSet) {
  Params p;
  p.Set("k", 2.5);
  p.Set("n", int64_t{3});
  p.Set("v", glm::dvec3(1, 2, 3));
  EXPECT_EQ(p.Real("k"), 2.5);
  EXPECT_EQ(p.Int("n"), 3);
  EXPECT_EQ(p.Vec3("v").y, 2.0);
  EXPECT_TRUE(p.Has("k"));
  EXPECT_FALSE(p.Has("missing"));
}

TEST(BuildTag, HostAndThisTranslationUnitAgree) {
  EXPECT_EQ(static_cast<unsigned long long>(CHOREO_BUILD_TAG), SdkBuildTag());
}

}  // namespace
}  // namespace choreo::sdk
