// Settings structs with field tables (settings.h): the schema, the defaults, the reader and live
// updates all follow from one declaration per parameter; the kernel's validation serves them.
#include "choreo/sdk/settings.h"

#include <gtest/gtest.h>

#include "choreo/core/param_validation.h"
#include "choreo/core/schema_json.h"
#include "choreo/sdk/plugin.h"

namespace choreo::sdk {
namespace {

enum class Gait { kAuto, kUndulation, kRectilinear };

struct Block {
  double scale = 2.0;
  static FieldList<Block> Fields() {
    return sdk::Fields<Block>(sdk::Field("scale", &Block::scale, "1", {0.0, 10.0}, "Scale."));
  }
};

constexpr ParamSpec kPoint[] = {
    sdk::Real("t", "s", 0.0, {0.0, 100.0}, "Time."),
    sdk::Vec3("p", "m", "(0, 0, 0)", kAnyReal, "Point."),
};

struct Snake {
  int segments = 15;
  double stiffness = 4.0;
  bool floor = true;
  std::string name = "it's";
  Gait gait = Gait::kUndulation;
  glm::dvec3 origin{1.0, 2.0, 3.0};
  std::vector<double> pinned{0.0, 3.0};
  ObjectRef target;
  RecordList path;
  Grid heights{1, 2, {0.5, 1.5}};
  Block block;
  int not_a_parameter = 7;

  static FieldList<Snake> Fields() {
    using S = Snake;
    return sdk::Fields<S>(
        sdk::Field("segments", &S::segments, {2, 256}, "Segments."),
        sdk::Field("stiffness", &S::stiffness, "N/m", {1e-9, 1e6}, "Stiffness.", CHOREO_PARAM_LIVE),
        sdk::Field("floor", &S::floor, "Floor."), sdk::Field("name", &S::name, "Name."),
        sdk::EnumField("gait", &S::gait, "auto|undulation|rectilinear", "Gait."),
        sdk::Field("origin", &S::origin, "m", kAnyReal, "Origin."),
        sdk::Field("pinned", &S::pinned, "1", {0.0, 100.0}, "Pinned."),
        sdk::Field("target", &S::target, "simulator", "Target.", true),
        sdk::Field("path", &S::path, kPoint, {0, 4}, "Path."),
        sdk::Field("heights", &S::heights, "m", {0.0, 5.0}, {1, 0}, {2, 2}, "Heights."),
        sdk::Embed(&S::block));
  }
};

Snake Worm() {
  Snake s;
  s.stiffness = 0.5;
  s.gait = Gait::kRectilinear;
  s.not_a_parameter = 9;
  return s;
}

const ParamSpec& Find(const Schema& schema, std::string_view name) {
  for (const ParamSpec& s : schema.specs()) {
    if (name == s.name) return s;
  }
  ADD_FAILURE() << "no spec " << name;
  return schema.specs()[0];
}

Params Validated(const Schema& schema, const std::map<std::string, Value>& raw) {
  std::vector<std::string> problems;
  Params p = core::ValidateParams(schema.data(), schema.size(), raw, problems);
  for (const auto& m : problems) ADD_FAILURE() << m;
  return p;
}

TEST(SchemaOf, TakesTypesFromMembersAndDefaultsFromTheStruct) {
  const Schema schema = SchemaOf<Snake>();
  ASSERT_EQ(schema.size(), 11u);
  EXPECT_EQ(Find(schema, "segments").type, CHOREO_PARAM_INT);
  EXPECT_EQ(Find(schema, "segments").default_number, 15.0);
  EXPECT_TRUE(Find(schema, "stiffness").flags & CHOREO_PARAM_LIVE);
  EXPECT_EQ(Find(schema, "gait").type, CHOREO_PARAM_ENUM);
  EXPECT_STREQ(Find(schema, "gait").default_text, "undulation");
  EXPECT_STREQ(Find(schema, "name").default_text, "it's");  // strings kept as written
  EXPECT_STREQ(Find(schema, "origin").default_text, "(1, 2, 3)");
  EXPECT_EQ(Find(schema, "path").type, CHOREO_PARAM_RECORD_LIST);
  EXPECT_EQ(Find(schema, "path").child_count, 2u);
  EXPECT_EQ(Find(schema, "scale").type, CHOREO_PARAM_REAL);  // embedded block
  // every default parses and validates, and equals the member's value
  const Params p = Validated(schema, {});
  EXPECT_EQ(p.Int("segments"), 15);
  EXPECT_EQ(p.String("name"), "it's");
  EXPECT_EQ(p.Vec3("origin"), glm::dvec3(1, 2, 3));
  EXPECT_EQ(p.RealList("pinned"), (std::vector<double>{0, 3}));
  EXPECT_EQ(p.GridValue("heights"), (Grid{1, 2, {0.5, 1.5}}));
  EXPECT_EQ(p.Real("scale"), 2.0);
  EXPECT_TRUE(p.Object("target").name.empty());
}

TEST(SchemaOf, APresetGivesItsOwnDefaults) {
  const Schema worm = SchemaOf<Snake>(Worm());
  EXPECT_EQ(Find(worm, "stiffness").default_number, 0.5);
  EXPECT_STREQ(Find(worm, "gait").default_text, "rectilinear");
}

TEST(Read, FillsTheStructFromValidatedParameters) {
  const Schema schema = SchemaOf<Snake>(Worm());
  const Params p = Validated(schema, {{"segments", int64_t{40}},
                                      {"gait", std::string("auto")},
                                      {"target", std::string("chain")},
                                      {"path", RecordList{Record{{{"t", int64_t{2}}}}}},
                                      {"scale", 3.0}});
  const Snake s = Read<Snake>(p, Worm());
  EXPECT_EQ(s.segments, 40);
  EXPECT_EQ(s.stiffness, 0.5);     // the preset's default
  EXPECT_EQ(s.gait, Gait::kAuto);  // choice i is enumerator i
  EXPECT_EQ(s.target.name, "chain");
  ASSERT_EQ(s.path.size(), 1u);
  EXPECT_EQ(std::get<double>(s.path[0].Get("t")), 2.0);
  EXPECT_EQ(std::get<glm::dvec3>(s.path[0].Get("p")), glm::dvec3(0.0));
  EXPECT_EQ(s.block.scale, 3.0);
  EXPECT_EQ(s.not_a_parameter, 9);  // members without a field keep the preset's values
}

TEST(SetLiveField, ChangesLiveFieldsOnly) {
  Snake s;
  EXPECT_TRUE(SetLiveField(s, "stiffness", Value{7.0}).ok());
  EXPECT_EQ(s.stiffness, 7.0);
  const Status refused = SetLiveField(s, "segments", Value{int64_t{3}});
  EXPECT_EQ(refused.message(), "parameter 'segments' cannot change while running");
  EXPECT_EQ(s.segments, 15);
}

TEST(SchemaJson, WritesChoicesAsAnArrayAndStructuredTypesWithTheirParts) {
  const Schema schema = SchemaOf<Snake>();
  const std::string gait = core::ParamSpecJson(Find(schema, "gait"));
  EXPECT_NE(gait.find("\"choices\": [\"auto\", \"undulation\", \"rectilinear\"]"),
            std::string::npos)
      << gait;
  EXPECT_NE(gait.find("\"default\": \"undulation\""), std::string::npos) << gait;
  const std::string target = core::ParamSpecJson(Find(schema, "target"));
  EXPECT_NE(target.find("\"object_kind\": \"simulator\""), std::string::npos) << target;
  const std::string path = core::ParamSpecJson(Find(schema, "path"));
  EXPECT_NE(path.find("\"fields\": [{\"name\": \"t\""), std::string::npos) << path;
  EXPECT_NE(path.find("\"count\": {\"min\": 0, \"max\": 4}"), std::string::npos) << path;
  const std::string heights = core::ParamSpecJson(Find(schema, "heights"));
  EXPECT_NE(
      heights.find("\"rows\": {\"min\": 1, \"max\": null}, \"cols\": {\"min\": 2, \"max\": 2}"),
      std::string::npos)
      << heights;
  EXPECT_NE(heights.find("\"default\": [[0.5, 1.5]]"), std::string::npos) << heights;
}

TEST(FormatValue, WritesStructuredValuesAsPython) {
  EXPECT_EQ(FormatValue(Value{Record{{{"a", int64_t{1}}, {"b", std::string("x")}}}}),
            "{'a': 1, 'b': 'x'}");
  EXPECT_EQ(FormatValue(Value{Grid{2, 2, {1, 2, 3, 4.5}}}), "[[1, 2], [3, 4.5]]");
  EXPECT_EQ(FormatValue(Value{Tagged{"polyline", {Value{std::vector<glm::dvec3>{{0, 0, 1}}}}}}),
            "{'polyline': [(0, 0, 1)]}");
  EXPECT_EQ(FormatValue(Value{RecordList{}}), "[]");
}

}  // namespace
}  // namespace choreo::sdk
