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

// ---- structured types: records, record lists, grids, tagged values ----

constexpr sdk::ParamSpec kKeyframe[] = {
    sdk::Real("time", "s", 0.0, {0.0, 1e6}, "When."),
    sdk::Real("height", "m", 1.0, {-10.0, 10.0}, "How high."),
    sdk::Enum("ease", "linear", "linear|smooth", "Interpolation."),
};
constexpr sdk::ParamSpec kCircle[] = {
    sdk::Vec3("center", "m", "(0, 0, 0)", sdk::kAnyReal, "Centre."),
    sdk::Real("radius", "m", 1.0, {1e-6, 1e3}, "Radius."),
};
constexpr sdk::ParamSpec kShapes[] = {
    sdk::RecordParam("circle", kCircle, "A circle."),
    sdk::Vec3List("polyline", "m", "[]", sdk::kAnyReal, "Corners."),
};
constexpr sdk::ParamSpec kKeyframes = sdk::RecordListParam("keyframes", kKeyframe, {0, 3}, "Keys.");
constexpr sdk::ParamSpec kHeights =
    sdk::GridParam("heights", "m", {0.0, 5.0}, {1, 0}, {2, 2}, "Terrain heights.");
constexpr sdk::ParamSpec kShape = sdk::TaggedParam("shape", kShapes, "{'circle': {}}", "Shape.");

sdk::Record Rec(std::map<std::string, sdk::Value, std::less<>> fields) {
  return {std::move(fields)};
}

std::string ErrorOf(const ChoreoParamSpec& spec, const sdk::Value& raw) {
  auto v = ValidateValue(spec, raw);
  return v.ok() ? "(accepted)" : v.status().message();
}

TEST(ParseValueText, ReadsDictsListsOfDictsAndRows) {
  auto d = ParseValueText("{'time': 2, \"ease\": 'smooth'}");
  ASSERT_TRUE(d.ok());
  const auto& r = std::get<sdk::Record>(d.value());
  EXPECT_EQ(std::get<int64_t>(r.Get("time")), 2);
  EXPECT_EQ(std::get<std::string>(r.Get("ease")), "smooth");
  auto l = ParseValueText("[{'time': 0}, {'time': 1.5}]");
  ASSERT_TRUE(l.ok());
  EXPECT_EQ(std::get<sdk::RecordList>(l.value()).size(), 2u);
  auto g = ParseValueText("[[0, 1], [2, 3.5]]");
  ASSERT_TRUE(g.ok());
  const auto& grid = std::get<sdk::Grid>(g.value());
  EXPECT_EQ(grid.rows, 2u);
  EXPECT_EQ(grid.cols, 2u);
  EXPECT_EQ(grid.At(1, 1), 3.5);
  // rows three long stay 3-vectors (a VEC3_LIST or an N x 3 grid takes them)
  EXPECT_TRUE(
      std::holds_alternative<std::vector<glm::dvec3>>(ParseValueText("[[0, 1, 2]]").value()));
  EXPECT_EQ(
      ParseValueText("[[0, 1], [2]]").status().message(),
      "row 1 has 1 numbers, row 0 has 2 (a grid's rows must be equally long) in '[[0, 1], [2]]'");
  EXPECT_FALSE(ParseValueText("{'time' 2}").ok());
}

TEST(ValidateValue, ABareListIsTheFirstAlternativeThatTakesAList) {
  auto v = ValidateValue(kShape, std::vector<glm::dvec3>{{0, 0, 0}, {1, 0, 0}});
  ASSERT_TRUE(v.ok()) << v.status().message();
  const auto& t = std::get<sdk::Tagged>(v.value());
  EXPECT_EQ(t.tag, "polyline");
  EXPECT_EQ(std::get<std::vector<glm::dvec3>>(t.value()).size(), 2u);
  // without a list alternative a list is the wrong type
  static constexpr sdk::ParamSpec kRound[] = {sdk::RecordParam("circle", kCircle, "A circle.")};
  static constexpr sdk::ParamSpec kOnlyRound =
      sdk::TaggedParam("shape", kRound, "{'circle': {}}", "S.");
  EXPECT_THAT(ErrorOf(kOnlyRound, std::vector<double>{1, 2}),
              ::testing::HasSubstr("expected a one-key dict {tag: value} with tag one of circle"));
}

TEST(ValidateValue, RecordListFillsFieldDefaultsAndNamesIndexAndField) {
  sdk::RecordList given = {Rec({{"time", 0.0}}), Rec({{"time", int64_t{1}}, {"height", 2.0}}),
                           Rec({{"time", -1.0}})};
  EXPECT_EQ(ErrorOf(kKeyframes, given),
            "parameter 'keyframes'[2].time = -1 is out of range [0, 1000000] (unit s)");
  given.pop_back();
  auto v = ValidateValue(kKeyframes, given);
  ASSERT_TRUE(v.ok()) << v.status().message();
  const auto& out = std::get<sdk::RecordList>(v.value());
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(std::get<double>(out[0].Get("height")), 1.0);  // the field's default
  EXPECT_EQ(std::get<std::string>(out[0].Get("ease")), "linear");
  EXPECT_EQ(std::get<double>(out[1].Get("time")), 1.0);  // an int taken as a real
  EXPECT_EQ(ErrorOf(kKeyframes, sdk::RecordList{Rec({{"tme", 0.0}})}),
            "parameter 'keyframes'[0] has no field 'tme'; did you mean 'time'?");
  EXPECT_EQ(ErrorOf(kKeyframes, sdk::RecordList{Rec({{"ease", std::string("smoth")}})}),
            "parameter 'keyframes'[0].ease = 'smoth' is not one of linear|smooth; did you mean "
            "'smooth'?");
  EXPECT_EQ(ErrorOf(kKeyframes, sdk::RecordList(4, Rec({}))),
            "parameter 'keyframes' has 4 records; expected at most 3");
  EXPECT_EQ(ErrorOf(kKeyframes, std::vector<double>{1, 2}),
            "parameter 'keyframes' = [1, 2] has the wrong type: expected a list of dicts, got list "
            "of reals");
  // [] from a scene arrives as an empty real list
  EXPECT_TRUE(ValidateValue(kKeyframes, std::vector<double>{}).ok());
}

TEST(ValidateValue, GridChecksShapeAndEveryElement) {
  sdk::Grid g{2, 2, {0, 1, 2, 7}};
  EXPECT_EQ(ErrorOf(kHeights, g), "parameter 'heights'[1][1] = 7 is out of range [0, 5]");
  g.values[3] = 3;
  ASSERT_TRUE(ValidateValue(kHeights, g).ok());
  EXPECT_EQ(ErrorOf(kHeights, sdk::Grid{1, 3, {0, 0, 0}}),
            "parameter 'heights' has 3 columns; expected exactly 2");
  EXPECT_EQ(ErrorOf(kHeights, std::vector<double>{}),
            "parameter 'heights' has 0 rows; expected at least 1");
  // rows of three arrive as 3-vectors and make an N x 3 grid
  constexpr sdk::ParamSpec wide =
      sdk::GridParam("wide", "m", sdk::kAnyReal, {0, 0}, {3, 3}, "Wide.");
  auto v = ValidateValue(wide, std::vector<glm::dvec3>{{1, 2, 3}, {4, 5, 6}});
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(std::get<sdk::Grid>(v.value()), (sdk::Grid{2, 3, {1, 2, 3, 4, 5, 6}}));
  // a grid without rows needs a scene value; one that allows none defaults to empty
  EXPECT_TRUE(kHeights.flags & CHOREO_PARAM_REQUIRED);
  EXPECT_EQ(std::get<sdk::Grid>(DefaultValue(wide).value()).rows, 0u);
}

TEST(ValidateValue, TaggedPicksTheAlternativeAndValidatesItsShape) {
  auto v = ValidateValue(kShape, Rec({{"circle", Rec({{"radius", 2.0}})}}));
  ASSERT_TRUE(v.ok()) << v.status().message();
  const auto& t = std::get<sdk::Tagged>(v.value());
  EXPECT_EQ(t.tag, "circle");
  EXPECT_EQ(std::get<double>(std::get<sdk::Record>(t.value()).Get("radius")), 2.0);
  EXPECT_EQ(std::get<glm::dvec3>(std::get<sdk::Record>(t.value()).Get("center")), glm::dvec3(0.0));
  auto p =
      ValidateValue(kShape, Rec({{"polyline", std::vector<glm::dvec3>{{0, 0, 0}, {1, 0, 0}}}}));
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(std::get<std::vector<glm::dvec3>>(std::get<sdk::Tagged>(p.value()).value()).size(), 2u);
  EXPECT_EQ(ErrorOf(kShape, Rec({{"circle", Rec({{"radius", -1.0}})}})),
            "parameter 'shape'.circle.radius = -1 is out of range [1e-06, 1000] (unit m)");
  EXPECT_EQ(ErrorOf(kShape, Rec({{"circel", Rec({})}})),
            "parameter 'shape' has the unknown tag 'circel'; expected one of circle|polyline; did "
            "you mean 'circle'?");
  EXPECT_THAT(ErrorOf(kShape, Rec({{"circle", Rec({})}, {"polyline", std::vector<double>{}}})),
              HasSubstr("has the wrong type: expected a one-key dict {tag: value} with tag one of "
                        "circle|polyline, got dict"));
  // a tag alone takes that alternative's default; the default parses from its text
  EXPECT_EQ(std::get<sdk::Tagged>(ValidateValue(kShape, std::string("polyline")).value()).tag,
            "polyline");
  auto d = DefaultValue(kShape);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(std::get<sdk::Tagged>(d.value()).tag, "circle");
}

TEST(ValidateValue, RecordRequiresFieldsWithoutDefaults) {
  static constexpr sdk::ParamSpec fields[] = {
      sdk::RequiredReal("mass", "kg", {0.0, 1e3}, "Mass."),
      sdk::Real("scale", "1", 1.0, {0.0, 10.0}, "Scale."),
  };
  constexpr sdk::ParamSpec body = sdk::RecordParam("body", fields, "A body.", true);
  EXPECT_EQ(ErrorOf(body, Rec({{"scale", 2.0}})),
            "parameter 'body'.mass (real) is required: Mass.");
  EXPECT_EQ(
      ErrorOf(body, std::vector<double>{1.0}),
      "parameter 'body' = [1] has the wrong type: expected a dict of fields, got list of reals");
  std::vector<std::string> problems;
  (void)ValidateParams(&body, 1, {}, problems);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "parameter 'body' (record) is required: A body.");
}

}  // namespace
}  // namespace choreo::core
