// Parameter schemas and validated parameter values (DESIGN.md §3 "Parameters").
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "choreo/sdk/export.h"
#include "choreo/sdk/plugin_abi.h"

namespace choreo::sdk {

/// The C schema entry, used directly; see plugin_abi.h for the meaning of each field.
using ParamSpec = ChoreoParamSpec;

/// Parameter types, mirroring ChoreoParamType.
enum class ParamType : int {
  kReal = CHOREO_PARAM_REAL,
  kInt = CHOREO_PARAM_INT,
  kBool = CHOREO_PARAM_BOOL,
  kString = CHOREO_PARAM_STRING,
  kEnum = CHOREO_PARAM_ENUM,
  kPath = CHOREO_PARAM_PATH,
  kVec2 = CHOREO_PARAM_VEC2,
  kVec3 = CHOREO_PARAM_VEC3,
  kRealList = CHOREO_PARAM_REAL_LIST,
  kVec3List = CHOREO_PARAM_VEC3_LIST,
  kObject = CHOREO_PARAM_OBJECT,
};

/// The lowercase name of a parameter type ("real", "vec3", ...).
CHOREO_SDK_API const char* ParamTypeName(ChoreoParamType type);

/// A reference to another object of the world. `index`/`generation` form the handle; `name` is the
/// scene's name. A reference given by name has index == kUnresolved until the kernel resolves it.
struct ObjectRef {
  static constexpr uint32_t kUnresolved = 0xffffffffu;
  uint32_t index = kUnresolved;
  uint32_t generation = 0;
  std::string name;
  bool operator==(const ObjectRef& o) const {
    return index == o.index && generation == o.generation && name == o.name;
  }
};

/// A parameter value. After validation the alternative matches the spec's type: REAL → double,
/// INT → int64_t, BOOL → bool, STRING/ENUM/PATH → std::string, VEC2 → glm::dvec2, VEC3 →
/// glm::dvec3, REAL_LIST → std::vector<double>, VEC3_LIST → std::vector<glm::dvec3>, OBJECT →
/// ObjectRef. Before validation (from a scene), lists arrive as std::vector<double> or
/// std::vector<glm::dvec3> and numbers as int64_t or double.
using Value = std::variant<std::monostate, bool, int64_t, double, std::string, glm::dvec2,
                           glm::dvec3, std::vector<double>, std::vector<glm::dvec3>, ObjectRef>;

/// Formats a value the way a scene would write it ("1.5", "(0, 0, -9.81)", "'pyramid'").
CHOREO_SDK_API std::string FormatValue(const Value& value);

/// Validated parameters of one object: every schema entry is present, typed and in range.
/// Accessors assert on a missing name or a wrong type (a programmer error: the schema says which).
class CHOREO_SDK_API Params {
 public:
  Params() = default;
  /// Sets (or replaces) one value. Used by the kernel after validation.
  void Set(std::string name, Value value) { values_[std::move(name)] = std::move(value); }
  /// True when `name` is present.
  bool Has(std::string_view name) const { return values_.find(std::string(name)) != values_.end(); }
  /// The raw value.
  const Value& Get(std::string_view name) const;

  double Real(std::string_view name) const;
  int64_t Int(std::string_view name) const;
  bool Bool(std::string_view name) const;
  /// STRING, ENUM and PATH values.
  const std::string& String(std::string_view name) const;
  glm::dvec2 Vec2(std::string_view name) const;
  glm::dvec3 Vec3(std::string_view name) const;
  const std::vector<double>& RealList(std::string_view name) const;
  const std::vector<glm::dvec3>& Vec3List(std::string_view name) const;
  const ObjectRef& Object(std::string_view name) const;

  /// All values, ordered by name.
  const std::map<std::string, Value, std::less<>>& values() const { return values_; }

 private:
  std::map<std::string, Value, std::less<>> values_;
};

/// Inclusive bounds of a numeric parameter.
struct Range {
  double min;
  double max;
};

/// An unbounded range.
inline constexpr Range kAnyReal{-1.7976931348623157e308, 1.7976931348623157e308};

// ---- constexpr schema helpers ----

/// A real parameter with a default. `unit` is SI, "1" when dimensionless.
constexpr ParamSpec Real(const char* name, const char* unit, double def, Range range,
                         const char* doc, uint32_t flags = 0) {
  return {name, CHOREO_PARAM_REAL, unit, range.min, range.max, def, nullptr, "", doc,
          flags | CHOREO_PARAM_NUMERIC_DEFAULT};
}
/// A real parameter the scene must give.
constexpr ParamSpec RequiredReal(const char* name, const char* unit, Range range, const char* doc,
                                 uint32_t flags = 0) {
  return {name, CHOREO_PARAM_REAL, unit, range.min, range.max, 0.0, nullptr, "", doc,
          flags | CHOREO_PARAM_REQUIRED};
}
/// An integer parameter with a default.
constexpr ParamSpec Int(const char* name, int64_t def, Range range, const char* doc,
                        uint32_t flags = 0) {
  return {name, CHOREO_PARAM_INT, "1", range.min, range.max, static_cast<double>(def), nullptr, "",
          doc, flags | CHOREO_PARAM_NUMERIC_DEFAULT};
}
/// A boolean parameter with a default.
constexpr ParamSpec Bool(const char* name, bool def, const char* doc, uint32_t flags = 0) {
  return {name, CHOREO_PARAM_BOOL, "", 0, 1, def ? 1.0 : 0.0, nullptr, "", doc,
          flags | CHOREO_PARAM_NUMERIC_DEFAULT};
}
/// A free-form string; `def` nullptr makes it required.
constexpr ParamSpec String(const char* name, const char* def, const char* doc, uint32_t flags = 0) {
  return {name, CHOREO_PARAM_STRING, "", 0, 0, 0, def, "", doc,
          flags | (def ? 0u : CHOREO_PARAM_REQUIRED)};
}
/// One of `choices` ("a|b|c"); `def` must be among them.
constexpr ParamSpec Enum(const char* name, const char* def, const char* choices, const char* doc,
                         uint32_t flags = 0) {
  return {name, CHOREO_PARAM_ENUM, "", 0, 0, 0, def, choices, doc,
          flags | (def ? 0u : CHOREO_PARAM_REQUIRED)};
}
/// A file path, relative paths taken from the scene's folder; `def` nullptr makes it required.
constexpr ParamSpec Path(const char* name, const char* def, const char* doc, uint32_t flags = 0) {
  return {name, CHOREO_PARAM_PATH, "", 0, 0, 0, def, "", doc,
          flags | (def ? 0u : CHOREO_PARAM_REQUIRED)};
}
/// A 2-vector; `def` is scene text such as "(0, 1)"; bounds apply per component.
constexpr ParamSpec Vec2(const char* name, const char* unit, const char* def, Range range,
                         const char* doc, uint32_t flags = 0) {
  return {name, CHOREO_PARAM_VEC2, unit, range.min, range.max, 0, def, "", doc,
          flags | (def ? 0u : CHOREO_PARAM_REQUIRED)};
}
/// A 3-vector; `def` is scene text such as "(0, 0, -9.81)"; bounds apply per component.
constexpr ParamSpec Vec3(const char* name, const char* unit, const char* def, Range range,
                         const char* doc, uint32_t flags = 0) {
  return {name, CHOREO_PARAM_VEC3, unit, range.min, range.max, 0, def, "", doc,
          flags | (def ? 0u : CHOREO_PARAM_REQUIRED)};
}
/// A list of reals; `def` is scene text such as "[]" or "[0, 3]"; bounds apply per element.
constexpr ParamSpec RealList(const char* name, const char* unit, const char* def, Range range,
                             const char* doc, uint32_t flags = 0) {
  return {name, CHOREO_PARAM_REAL_LIST, unit, range.min, range.max, 0, def, "", doc,
          flags | (def ? 0u : CHOREO_PARAM_REQUIRED)};
}
/// A list of 3-vectors; `def` is scene text such as "[(0, 0, 1)]".
constexpr ParamSpec Vec3List(const char* name, const char* unit, const char* def, Range range,
                             const char* doc, uint32_t flags = 0) {
  return {name, CHOREO_PARAM_VEC3_LIST, unit, range.min, range.max, 0, def, "", doc,
          flags | (def ? 0u : CHOREO_PARAM_REQUIRED)};
}
/// Another object of the world, given by handle or name. `kind` names the kind expected
/// ("simulator", "environment", ...) or "" for any. Required unless `optional`.
constexpr ParamSpec ObjectParam(const char* name, const char* kind, const char* doc,
                                bool optional = false) {
  return {name, CHOREO_PARAM_OBJECT, "", 0, 0, 0, optional ? "" : nullptr, kind, doc,
          optional ? 0u : CHOREO_PARAM_REQUIRED};
}

}  // namespace choreo::sdk
