// Parameter schemas and validated parameter values (DESIGN.md §3 "Parameters").
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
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
  kRecord = CHOREO_PARAM_RECORD,
  kRecordList = CHOREO_PARAM_RECORD_LIST,
  kGrid = CHOREO_PARAM_GRID,
  kTagged = CHOREO_PARAM_TAGGED,
  kMotion = CHOREO_PARAM_MOTION,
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

/// A 2-D array of reals, row-major: `values[r * cols + c]`.
struct Grid {
  uint32_t rows = 0;
  uint32_t cols = 0;
  std::vector<double> values;
  /// The element at row `r`, column `c` (unchecked).
  double At(uint32_t r, uint32_t c) const { return values[static_cast<size_t>(r) * cols + c]; }
  bool operator==(const Grid& o) const {
    return rows == o.rows && cols == o.cols && values == o.values;
  }
};

struct Record;
struct Tagged;
struct Motion;
/// A motion handed to an object (MOTION): shared and read-only, so a scene may keep editing its
/// own copy. Null when the parameter was left empty.
using MotionPtr = std::shared_ptr<const Motion>;
/// A list of records (RECORD_LIST).
using RecordList = std::vector<Record>;

/// A parameter value. After validation the alternative matches the spec's type: REAL → double,
/// INT → int64_t, BOOL → bool, STRING/ENUM/PATH → std::string, VEC2 → glm::dvec2, VEC3 →
/// glm::dvec3, REAL_LIST → std::vector<double>, VEC3_LIST → std::vector<glm::dvec3>, OBJECT →
/// ObjectRef, RECORD → Record, RECORD_LIST → RecordList, GRID → Grid, TAGGED → Tagged, MOTION →
/// MotionPtr (a BVH path is read by the kernel, with scale 0.01 and Y up). Before
/// validation (from a scene), lists arrive as std::vector<double> or std::vector<glm::dvec3>,
/// numbers as int64_t or double, a dict as a Record, a list of dicts as a RecordList and a list of
/// equally long number lists (other than 3 long) as a Grid.
using Value = std::variant<std::monostate, bool, int64_t, double, std::string, glm::dvec2,
                           glm::dvec3, std::vector<double>, std::vector<glm::dvec3>, ObjectRef,
                           Record, RecordList, Grid, Tagged, MotionPtr>;

/// A record: named values. After validation every field of the schema is present (defaults filled
/// in) and typed; before it, the keys a scene gave.
struct Record {
  std::map<std::string, Value, std::less<>> fields;
  /// The field `name`; asserts when it is missing (a programmer error: the schema says which).
  CHOREO_SDK_API const Value& Get(std::string_view name) const;
};

/// One of several named shapes: the tag names the alternative (`"circle"`), `value` holds its
/// value, typed by the alternative's spec. (A one-element list, because a variant cannot hold
/// itself directly.)
struct Tagged {
  std::string tag;
  std::vector<Value> body;
  /// The alternative's value; asserts when empty.
  CHOREO_SDK_API const Value& value() const;
};

/// Equal when every field is.
inline bool operator==(const Record& a, const Record& b) { return a.fields == b.fields; }
/// Equal when the tag and the value are.
inline bool operator==(const Tagged& a, const Tagged& b) {
  return a.tag == b.tag && a.body == b.body;
}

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
  const Record& RecordValue(std::string_view name) const;
  const RecordList& Records(std::string_view name) const;
  const Grid& GridValue(std::string_view name) const;
  const Tagged& TaggedValue(std::string_view name) const;
  /// MOTION values (null when the parameter was left empty).
  const MotionPtr& MotionValue(std::string_view name) const;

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

/// How many records a list may hold, or how many rows or columns a grid has: inclusive, `max` 0
/// means no upper limit, `min == max` fixes the count.
using Extent = ChoreoExtent;

/// Any count.
inline constexpr Extent kAnyCount{0, 0};

// ---- constexpr schema helpers ----

namespace detail {
// every field of the C struct, so no helper leaves one to chance
constexpr ParamSpec Spec(const char* name, ChoreoParamType type, const char* unit, Range range,
                         double def_number, const char* def_text, const char* choices,
                         const char* doc, uint32_t flags, const ParamSpec* children = nullptr,
                         uint32_t child_count = 0, Extent rows = kAnyCount,
                         Extent cols = kAnyCount) {
  return {name,  type,     unit,     range.min,   range.max, def_number, def_text,
          choices, doc,    flags,    children,    child_count, rows,     cols};
}
constexpr uint32_t RequiredIfNull(const char* def) { return def ? 0u : CHOREO_PARAM_REQUIRED; }
}  // namespace detail

/// A real parameter with a default. `unit` is SI, "1" when dimensionless.
constexpr ParamSpec Real(const char* name, const char* unit, double def, Range range,
                         const char* doc, uint32_t flags = 0) {
  return detail::Spec(name, CHOREO_PARAM_REAL, unit, range, def, nullptr, "", doc,
                      flags | CHOREO_PARAM_NUMERIC_DEFAULT);
}
/// A real parameter the scene must give.
constexpr ParamSpec RequiredReal(const char* name, const char* unit, Range range, const char* doc,
                                 uint32_t flags = 0) {
  return detail::Spec(name, CHOREO_PARAM_REAL, unit, range, 0.0, nullptr, "", doc,
                      flags | CHOREO_PARAM_REQUIRED);
}
/// An integer parameter with a default.
constexpr ParamSpec Int(const char* name, int64_t def, Range range, const char* doc,
                        uint32_t flags = 0) {
  return detail::Spec(name, CHOREO_PARAM_INT, "1", range, static_cast<double>(def), nullptr, "",
                      doc, flags | CHOREO_PARAM_NUMERIC_DEFAULT);
}
/// A boolean parameter with a default.
constexpr ParamSpec Bool(const char* name, bool def, const char* doc, uint32_t flags = 0) {
  return detail::Spec(name, CHOREO_PARAM_BOOL, "", {0, 1}, def ? 1.0 : 0.0, nullptr, "", doc,
                      flags | CHOREO_PARAM_NUMERIC_DEFAULT);
}
/// A free-form string; `def` nullptr makes it required.
constexpr ParamSpec String(const char* name, const char* def, const char* doc, uint32_t flags = 0) {
  return detail::Spec(name, CHOREO_PARAM_STRING, "", {0, 0}, 0, def, "", doc,
                      flags | detail::RequiredIfNull(def));
}
/// One of `choices` ("a|b|c"); `def` must be among them.
constexpr ParamSpec Enum(const char* name, const char* def, const char* choices, const char* doc,
                         uint32_t flags = 0) {
  return detail::Spec(name, CHOREO_PARAM_ENUM, "", {0, 0}, 0, def, choices, doc,
                      flags | detail::RequiredIfNull(def));
}
/// A file path, relative paths taken from the scene's folder; `def` nullptr makes it required.
constexpr ParamSpec Path(const char* name, const char* def, const char* doc, uint32_t flags = 0) {
  return detail::Spec(name, CHOREO_PARAM_PATH, "", {0, 0}, 0, def, "", doc,
                      flags | detail::RequiredIfNull(def));
}
/// A 2-vector; `def` is scene text such as "(0, 1)"; bounds apply per component.
constexpr ParamSpec Vec2(const char* name, const char* unit, const char* def, Range range,
                         const char* doc, uint32_t flags = 0) {
  return detail::Spec(name, CHOREO_PARAM_VEC2, unit, range, 0, def, "", doc,
                      flags | detail::RequiredIfNull(def));
}
/// A 3-vector; `def` is scene text such as "(0, 0, -9.81)"; bounds apply per component.
constexpr ParamSpec Vec3(const char* name, const char* unit, const char* def, Range range,
                         const char* doc, uint32_t flags = 0) {
  return detail::Spec(name, CHOREO_PARAM_VEC3, unit, range, 0, def, "", doc,
                      flags | detail::RequiredIfNull(def));
}
/// A list of reals; `def` is scene text such as "[]" or "[0, 3]"; bounds apply per element.
constexpr ParamSpec RealList(const char* name, const char* unit, const char* def, Range range,
                             const char* doc, uint32_t flags = 0) {
  return detail::Spec(name, CHOREO_PARAM_REAL_LIST, unit, range, 0, def, "", doc,
                      flags | detail::RequiredIfNull(def));
}
/// A list of 3-vectors; `def` is scene text such as "[(0, 0, 1)]".
constexpr ParamSpec Vec3List(const char* name, const char* unit, const char* def, Range range,
                             const char* doc, uint32_t flags = 0) {
  return detail::Spec(name, CHOREO_PARAM_VEC3_LIST, unit, range, 0, def, "", doc,
                      flags | detail::RequiredIfNull(def));
}
/// Another object of the world, given by handle or name. `kind` names the kind expected
/// ("simulator", "environment", ...) or "" for any. Required unless `optional`.
constexpr ParamSpec ObjectParam(const char* name, const char* kind, const char* doc,
                                bool optional = false) {
  return detail::Spec(name, CHOREO_PARAM_OBJECT, "", {0, 0}, 0, optional ? "" : nullptr, kind,
                      doc, optional ? 0u : CHOREO_PARAM_REQUIRED);
}
/// One record with the named, typed `fields` (REAL, INT, BOOL, STRING, ENUM, VEC2, VEC3,
/// REAL_LIST, VEC3_LIST), each with its own bounds and default. A scene gives a dict; fields it
/// leaves out take their defaults. `required` makes the scene give the record (and then every
/// field without a default). `fields` must outlive the schema (a namespace-scope constexpr array).
template <size_t N>
constexpr ParamSpec RecordParam(const char* name, const ParamSpec (&fields)[N], const char* doc,
                                bool required = false, uint32_t flags = 0) {
  return detail::Spec(name, CHOREO_PARAM_RECORD, "", {0, 0}, 0, required ? nullptr : "{}", "", doc,
                      flags | (required ? CHOREO_PARAM_REQUIRED : 0u), fields,
                      static_cast<uint32_t>(N));
}
/// A list of records with the named, typed `fields` (keyframes, poses, control points), between
/// `count.min` and `count.max` of them. A scene gives a list of dicts; the default is the empty
/// list, so `count.min` > 0 makes the parameter required.
template <size_t N>
constexpr ParamSpec RecordListParam(const char* name, const ParamSpec (&fields)[N], Extent count,
                                    const char* doc, uint32_t flags = 0) {
  return detail::Spec(name, CHOREO_PARAM_RECORD_LIST, "", {0, 0}, 0,
                      count.min > 0 ? nullptr : "[]", "", doc,
                      flags | (count.min > 0 ? CHOREO_PARAM_REQUIRED : 0u), fields,
                      static_cast<uint32_t>(N), count);
}
/// A 2-D array of reals (terrain heights), `rows` × `cols` (each fixed or within bounds), every
/// element in `range`. A scene gives a list of rows (or a 2-D numpy array). The default is the
/// empty grid when the extents allow zero rows, otherwise the scene must give it.
constexpr ParamSpec GridParam(const char* name, const char* unit, Range range, Extent rows,
                              Extent cols, const char* doc, uint32_t flags = 0) {
  return detail::Spec(name, CHOREO_PARAM_GRID, unit, range, 0, rows.min > 0 ? nullptr : "[]", "",
                      doc, flags | (rows.min > 0 ? CHOREO_PARAM_REQUIRED : 0u), nullptr, 0, rows,
                      cols);
}
/// One of several named shapes: each entry of `alternatives` is one tag (its name) and the shape
/// of its value (its type, bounds and fields). A scene gives a one-key dict,
/// `{"circle": {"radius": 2}}` or `{"polyline": [(0, 0, 0), (1, 0, 0)]}`. `def` is the default
/// in the same form as text (`"{'circle': {}}"`), or nullptr for a required parameter.
template <size_t N>
constexpr ParamSpec TaggedParam(const char* name, const ParamSpec (&alternatives)[N],
                                const char* def, const char* doc, uint32_t flags = 0) {
  return detail::Spec(name, CHOREO_PARAM_TAGGED, "", {0, 0}, 0, def, "", doc,
                      flags | detail::RequiredIfNull(def), alternatives,
                      static_cast<uint32_t>(N));
}

}  // namespace choreo::sdk
