// One declaration per parameter: a settings struct with default member initialisers and a field
// table, from which the schema (SchemaOf), the reader (Read) and live updates (SetLiveField)
// follow. The kernel validates against the schema before any object is created, so a
// constructor only checks rules across fields that a schema cannot express. After Jolt's
// Settings→Create.
//
//   struct ChainSettings {
//     int masses = 10;
//     double stiffness = 100.0;
//     static sdk::FieldList<ChainSettings> Fields() {
//       using S = ChainSettings;
//       return sdk::Fields<S>(
//           sdk::Field("masses", &S::masses, {2, 1e7}, "Number of point masses."),
//           sdk::Field("stiffness", &S::stiffness, "N/m", {1e-9, 1e12}, "Spring constant.",
//                      CHOREO_PARAM_LIVE));
//     }
//   };
//   class Chain : public sdk::Simulator {
//    public:
//     using Settings = ChainSettings;
//     Chain(const Settings& settings, sdk::Host& host);
//   };
//   CHOREO_PLUGIN("me.chain", "1.0.0", sdk::MakeFactory<Chain>("chain", "A chain of masses"));
//
// The defaults come from a default-constructed struct, or from T::Defaults() when the type
// defines it (a preset: the snake and the worm share one struct with different defaults).
#pragma once

#include <algorithm>
#include <concepts>
#include <deque>
#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "choreo/sdk/params.h"
#include "choreo/sdk/status.h"

namespace choreo::sdk {

/// One parameter of the settings struct `S`: its schema entry (the default is left out; SchemaOf
/// takes it from a defaults instance) and how to copy a validated value into and out of `S`.
template <class S>
struct SettingsField {
  /// The schema entry without its default.
  ParamSpec spec;
  /// Stores a validated value (of the schema's type) into its member.
  std::function<void(S&, const Value&)> set;
  /// The member's value as a Value of the schema's type (SchemaOf formats the default from it).
  std::function<Value(const S&)> get;
};

/// The field table of a settings struct, in schema order.
template <class S>
using FieldList = std::vector<SettingsField<S>>;

namespace detail {

template <class S>
void AppendFields(FieldList<S>& out, SettingsField<S> f) {
  out.push_back(std::move(f));
}
template <class S>
void AppendFields(FieldList<S>& out, FieldList<S> more) {
  for (auto& f : more) out.push_back(std::move(f));
}

template <class S, class M>
SettingsField<S> MakeField(ParamSpec spec, M S::*member) {
  return {spec, [member](S& s, const Value& v) { s.*member = std::get<M>(v); },
          [member](const S& s) { return Value{s.*member}; }};
}

// index of `choice` in "a|b|c", or -1
inline int ChoiceIndex(const char* choices, std::string_view choice) {
  std::string_view all(choices ? choices : "");
  int index = 0;
  size_t at = 0;
  while (at <= all.size()) {
    size_t bar = all.find('|', at);
    if (bar == std::string_view::npos) bar = all.size();
    if (all.substr(at, bar - at) == choice) return index;
    ++index;
    at = bar + 1;
  }
  return -1;
}

// choice number `index` of "a|b|c", or "" past the end
inline std::string ChoiceName(const char* choices, int index) {
  std::string_view all(choices ? choices : "");
  size_t at = 0;
  for (int i = 0; at <= all.size(); ++i) {
    size_t bar = all.find('|', at);
    if (bar == std::string_view::npos) bar = all.size();
    if (i == index) return std::string(all.substr(at, bar - at));
    at = bar + 1;
  }
  return "";
}

}  // namespace detail

/// The field table from fields and (for shared blocks such as the character parameters) whole
/// field lists, in order.
template <class S, class... Items>
FieldList<S> Fields(Items&&... items) {
  FieldList<S> out;
  (detail::AppendFields<S>(out, std::forward<Items>(items)), ...);
  return out;
}

// ---- one overload per member type: the member's type decides the parameter's type ----

/// A REAL parameter stored in a double member. `unit` is SI, "1" when dimensionless. Pass
/// CHOREO_PARAM_REQUIRED in `flags` for a value the scene must give (the member's value is then
/// no default).
template <class S>
SettingsField<S> Field(const char* name, double S::*member, const char* unit, Range range,
                       const char* doc, uint32_t flags = 0) {
  return detail::MakeField(detail::Spec(name, CHOREO_PARAM_REAL, unit, range, 0, nullptr, "", doc,
                                        flags),
                           member);
}

/// An INT parameter stored in an integer member (int, int64_t, uint32_t, ...).
template <class S, std::integral I>
  requires(!std::same_as<I, bool>)
SettingsField<S> Field(const char* name, I S::*member, Range range, const char* doc,
                       uint32_t flags = 0) {
  return {detail::Spec(name, CHOREO_PARAM_INT, "1", range, 0, nullptr, "", doc, flags),
          [member](S& s, const Value& v) { s.*member = static_cast<I>(std::get<int64_t>(v)); },
          [member](const S& s) { return Value{static_cast<int64_t>(s.*member)}; }};
}

/// A BOOL parameter stored in a bool member.
template <class S>
SettingsField<S> Field(const char* name, bool S::*member, const char* doc, uint32_t flags = 0) {
  return detail::MakeField(
      detail::Spec(name, CHOREO_PARAM_BOOL, "", {0, 1}, 0, nullptr, "", doc, flags), member);
}

/// A STRING parameter stored in a std::string member.
template <class S>
SettingsField<S> Field(const char* name, std::string S::*member, const char* doc,
                       uint32_t flags = 0) {
  return detail::MakeField(
      detail::Spec(name, CHOREO_PARAM_STRING, "", {0, 0}, 0, nullptr, "", doc, flags), member);
}

/// A PATH parameter (relative paths taken from the scene's folder) stored in a std::string.
template <class S>
SettingsField<S> PathField(const char* name, std::string S::*member, const char* doc,
                           uint32_t flags = 0) {
  return detail::MakeField(
      detail::Spec(name, CHOREO_PARAM_PATH, "", {0, 0}, 0, nullptr, "", doc, flags), member);
}

/// A MOTION parameter stored in a MotionPtr member: a choreo.Motion from Python, or the path of
/// a BVH file. Left empty it is null (pass CHOREO_PARAM_REQUIRED when a motion must be given).
template <class S>
SettingsField<S> MotionField(const char* name, MotionPtr S::*member, const char* doc,
                             uint32_t flags = 0) {
  return detail::MakeField(
      detail::Spec(name, CHOREO_PARAM_MOTION, "", {0, 0}, 0, nullptr, "", doc, flags), member);
}

/// An ENUM parameter, one of `choices` ("a|b|c"), stored in a std::string member.
template <class S>
SettingsField<S> EnumField(const char* name, std::string S::*member, const char* choices,
                           const char* doc, uint32_t flags = 0) {
  return detail::MakeField(
      detail::Spec(name, CHOREO_PARAM_ENUM, "", {0, 0}, 0, nullptr, choices, doc, flags), member);
}

/// An ENUM parameter stored in a C++ enum member: choice i of `choices` ("a|b|c") is the
/// enumerator with value i, so list the choices in the enumeration's order.
template <class S, class E>
  requires std::is_enum_v<E>
SettingsField<S> EnumField(const char* name, E S::*member, const char* choices, const char* doc,
                           uint32_t flags = 0) {
  return {detail::Spec(name, CHOREO_PARAM_ENUM, "", {0, 0}, 0, nullptr, choices, doc, flags),
          [member, choices](S& s, const Value& v) {
            s.*member = static_cast<E>(detail::ChoiceIndex(choices, std::get<std::string>(v)));
          },
          [member, choices](const S& s) {
            return Value{detail::ChoiceName(choices, static_cast<int>(s.*member))};
          }};
}

/// A VEC2 parameter stored in a glm::dvec2; bounds apply per component.
template <class S>
SettingsField<S> Field(const char* name, glm::dvec2 S::*member, const char* unit, Range range,
                       const char* doc, uint32_t flags = 0) {
  return detail::MakeField(
      detail::Spec(name, CHOREO_PARAM_VEC2, unit, range, 0, nullptr, "", doc, flags), member);
}

/// A VEC3 parameter stored in a glm::dvec3; bounds apply per component.
template <class S>
SettingsField<S> Field(const char* name, glm::dvec3 S::*member, const char* unit, Range range,
                       const char* doc, uint32_t flags = 0) {
  return detail::MakeField(
      detail::Spec(name, CHOREO_PARAM_VEC3, unit, range, 0, nullptr, "", doc, flags), member);
}

/// A REAL_LIST parameter stored in a std::vector<double>; bounds apply per element.
template <class S>
SettingsField<S> Field(const char* name, std::vector<double> S::*member, const char* unit,
                       Range range, const char* doc, uint32_t flags = 0) {
  return detail::MakeField(
      detail::Spec(name, CHOREO_PARAM_REAL_LIST, unit, range, 0, nullptr, "", doc, flags), member);
}

/// A VEC3_LIST parameter stored in a std::vector<glm::dvec3>; bounds apply per component.
template <class S>
SettingsField<S> Field(const char* name, std::vector<glm::dvec3> S::*member, const char* unit,
                       Range range, const char* doc, uint32_t flags = 0) {
  return detail::MakeField(
      detail::Spec(name, CHOREO_PARAM_VEC3_LIST, unit, range, 0, nullptr, "", doc, flags), member);
}

/// An OBJECT parameter (another object of the world) stored in an ObjectRef. `kind` names the
/// kind expected ("simulator", ...) or "" for any. Required unless `optional`.
template <class S>
SettingsField<S> Field(const char* name, ObjectRef S::*member, const char* kind, const char* doc,
                       bool optional = false) {
  return detail::MakeField(detail::Spec(name, CHOREO_PARAM_OBJECT, "", {0, 0}, 0, nullptr, kind,
                                        doc, optional ? 0u : CHOREO_PARAM_REQUIRED),
                           member);
}

/// A RECORD parameter stored in a Record: `fields` (a namespace-scope constexpr array of
/// scalar and vector specs made with sdk::Real, sdk::Int, ...) name its fields and their defaults.
template <class S, size_t N>
SettingsField<S> Field(const char* name, Record S::*member, const ParamSpec (&fields)[N],
                       const char* doc, uint32_t flags = 0) {
  return detail::MakeField(detail::Spec(name, CHOREO_PARAM_RECORD, "", {0, 0}, 0, nullptr, "", doc,
                                        flags, fields, static_cast<uint32_t>(N)),
                           member);
}

/// A RECORD_LIST parameter stored in a RecordList of between `count.min` and `count.max`
/// records with the given `fields`.
template <class S, size_t N>
SettingsField<S> Field(const char* name, RecordList S::*member, const ParamSpec (&fields)[N],
                       Extent count, const char* doc, uint32_t flags = 0) {
  return detail::MakeField(detail::Spec(name, CHOREO_PARAM_RECORD_LIST, "", {0, 0}, 0, nullptr, "",
                                        doc, flags, fields, static_cast<uint32_t>(N), count),
                           member);
}

/// A GRID parameter stored in a Grid of `rows` × `cols`, every element in `range`.
template <class S>
SettingsField<S> Field(const char* name, Grid S::*member, const char* unit, Range range,
                       Extent rows, Extent cols, const char* doc, uint32_t flags = 0) {
  return detail::MakeField(detail::Spec(name, CHOREO_PARAM_GRID, unit, range, 0, nullptr, "", doc,
                                        flags, nullptr, 0, rows, cols),
                           member);
}

/// A TAGGED parameter stored in a Tagged: one of `alternatives` (a namespace-scope constexpr
/// array; each entry's name is a tag and its spec the shape of the tag's value).
template <class S, size_t N>
SettingsField<S> Field(const char* name, Tagged S::*member, const ParamSpec (&alternatives)[N],
                       const char* doc, uint32_t flags = 0) {
  return detail::MakeField(detail::Spec(name, CHOREO_PARAM_TAGGED, "", {0, 0}, 0, nullptr, "", doc,
                                        flags, alternatives, static_cast<uint32_t>(N)),
                           member);
}

// (MOTION, a choreo.Motion or a BVH path, gets its overload here once the SDK's Motion exists.)

/// A parameter whose member is not of the parameter's type (an ENUM kept as a bool, say): `spec`
/// (made with sdk::Real, sdk::Enum, ...) gives name, type, bounds and doc, `set` stores a
/// validated value and `get` returns the member as a value of the spec's type. The spec's own
/// default is replaced by `get` of the defaults instance, as for every field.
template <class S>
SettingsField<S> CustomField(ParamSpec spec, std::function<void(S&, const Value&)> set,
                             std::function<Value(const S&)> get) {
  return {spec, std::move(set), std::move(get)};
}

/// The fields of a nested settings block `Sub` (for instance sdk::CharacterSettings), as fields
/// of `S` that read and write `(s.*member)`. The block's own Fields() give names and bounds.
template <class S, class Sub>
FieldList<S> Embed(Sub S::*member, FieldList<Sub> fields = Sub::Fields()) {
  FieldList<S> out;
  for (auto& f : fields) {
    out.push_back({f.spec,
                   [member, set = f.set](S& s, const Value& v) { set(s.*member, v); },
                   [member, get = f.get](const S& s) { return get(s.*member); }});
  }
  return out;
}

/// A schema built from a field table and a defaults instance. It owns the text of its
/// defaults, so keep it alive as long as its specs are used (MakeFactory keeps one per factory
/// for the plugin's lifetime).
class Schema {
 public:
  Schema() = default;
  Schema(const Schema&) = delete;
  Schema& operator=(const Schema&) = delete;
  Schema(Schema&&) = default;
  Schema& operator=(Schema&&) = default;

  /// The schema entries, defaults filled in.
  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* data() const { return specs_.data(); }
  uint32_t size() const { return static_cast<uint32_t>(specs_.size()); }

  /// Adds `spec` with `def` as its default (ignored when the spec is REQUIRED).
  void Add(ParamSpec spec, const Value& def) {
    if (spec.flags & CHOREO_PARAM_REQUIRED) {
      spec.default_text = nullptr;
    } else if (spec.type == CHOREO_PARAM_REAL || spec.type == CHOREO_PARAM_INT ||
               spec.type == CHOREO_PARAM_BOOL) {
      spec.flags |= CHOREO_PARAM_NUMERIC_DEFAULT;
      if (auto* d = std::get_if<double>(&def)) spec.default_number = *d;
      if (auto* i = std::get_if<int64_t>(&def)) spec.default_number = static_cast<double>(*i);
      if (auto* b = std::get_if<bool>(&def)) spec.default_number = *b ? 1.0 : 0.0;
    } else if (auto* s = std::get_if<std::string>(&def)) {
      // strings are kept as written (the kernel does not parse a string default)
      spec.default_text = texts_.emplace_back(*s).c_str();
    } else if (spec.type == CHOREO_PARAM_MOTION) {
      spec.default_text = "";  // a motion cannot be written as a default: empty = none
    } else if (auto* r = std::get_if<ObjectRef>(&def)) {
      spec.default_text = texts_.emplace_back(r->name.empty() ? "" : "@" + r->name).c_str();
    } else {
      spec.default_text = texts_.emplace_back(FormatValue(def)).c_str();
    }
    specs_.push_back(spec);
  }

 private:
  std::vector<ParamSpec> specs_;
  std::deque<std::string> texts_;  // a deque: adding never moves the strings specs point to
};

/// The field table of `S` (S::Fields()), built once.
template <class S>
const FieldList<S>& FieldsOf() {
  static const FieldList<S> fields = S::Fields();
  return fields;
}

/// The schema of `S` with the defaults of `defaults` (a default-constructed S unless a preset
/// is given).
template <class S>
Schema SchemaOf(const S& defaults = S{}) {
  Schema schema;
  for (const auto& f : FieldsOf<S>()) schema.Add(f.spec, f.get(defaults));
  return schema;
}

/// Fills `out` (a default-constructed S unless a preset is given, so members without a field keep
/// the preset's values) from validated parameters.
template <class S>
S Read(const Params& params, S out = S{}) {
  for (const auto& f : FieldsOf<S>()) f.set(out, params.Get(f.spec.name));
  return out;
}

/// Applies one LIVE parameter to `settings` between steps (the value is already validated).
/// Returns the error Object::SetLiveParam returns for a parameter that is not LIVE.
template <class S>
Status SetLiveField(S& settings, std::string_view name, const Value& value) {
  for (const auto& f : FieldsOf<S>()) {
    if (name != f.spec.name) continue;
    if (!(f.spec.flags & CHOREO_PARAM_LIVE)) break;
    f.set(settings, value);
    return Status::Ok();
  }
  return Status::Error("parameter '" + std::string(name) + "' cannot change while running");
}

}  // namespace choreo::sdk
