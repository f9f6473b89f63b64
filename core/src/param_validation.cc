// Scene value parsing and schema validation.
#include "choreo/core/param_validation.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "choreo/core/plugin_registry.h"
#include "choreo/sdk/motion.h"

namespace choreo::core {

namespace {

std::string Trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

// splits "a, (b, c), d" at top-level commas
std::vector<std::string> SplitTopLevel(std::string_view s) {
  std::vector<std::string> parts;
  int depth = 0;
  size_t start = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    char c = s[i];
    if (c == '(' || c == '[' || c == '{') ++depth;
    if (c == ')' || c == ']' || c == '}') --depth;
    if (c == ',' && depth == 0) {
      parts.push_back(Trim(s.substr(start, i - start)));
      start = i + 1;
    }
  }
  std::string last = Trim(s.substr(start));
  if (!last.empty() || !parts.empty()) parts.push_back(last);
  return parts;
}

bool ParseNumber(const std::string& s, sdk::Value& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  bool integral = s.find_first_of(".eEn") == std::string::npos;  // 'n' catches nan/inf
  if (integral) {
    long long v = std::strtoll(s.c_str(), &end, 10);
    if (end && *end == '\0') {
      out = static_cast<int64_t>(v);
      return true;
    }
  }
  double d = std::strtod(s.c_str(), &end);
  if (end && *end == '\0') {
    out = d;
    return true;
  }
  return false;
}

std::string RangeText(const ChoreoParamSpec& spec) {
  return "[" + sdk::FormatValue(spec.min) + ", " + sdk::FormatValue(spec.max) + "]";
}

// "parameter 'keyframes'[2].time": where in a parameter a value sits
std::string Label(const ChoreoParamSpec& spec) {
  return "parameter '" + std::string(spec.name) + "'";
}

std::string Head(const std::string& label, const sdk::Value& raw) {
  return label + " = " + sdk::FormatValue(raw);
}

// "exactly 4", "at least 1", "between 2 and 8", for record counts and grid shapes
std::string ExtentText(const ChoreoExtent& e) {
  if (e.max == 0) return "at least " + std::to_string(e.min);
  if (e.min == e.max) return "exactly " + std::to_string(e.min);
  if (e.min == 0) return "at most " + std::to_string(e.max);
  return "between " + std::to_string(e.min) + " and " + std::to_string(e.max);
}

bool InExtent(const ChoreoExtent& e, size_t n) { return n >= e.min && (e.max == 0 || n <= e.max); }

std::vector<std::string> SplitChoices(const char* text) {
  std::vector<std::string> choices;
  std::stringstream in(text ? text : "");
  std::string c;
  while (std::getline(in, c, '|')) choices.push_back(c);
  return choices;
}

bool InRange(const ChoreoParamSpec& spec, double x) {
  return !std::isnan(x) && x >= spec.min && x <= spec.max;
}

std::string TypeNameOf(const sdk::Value& v) {
  switch (v.index()) {
    case 0: return "None";
    case 1: return "bool";
    case 2: return "int";
    case 3: return "real";
    case 4: return "string";
    case 5: return "vec2";
    case 6: return "vec3";
    case 7: return "list of reals";
    case 8: return "list of vec3";
    case 9: return "object";
    case 10:
      return "dict";
    case 11:
      return "list of dicts";
    case 12:
      return "list of rows";
    case 13:
      return "tagged value";
    case 14:
      return "motion";
  }
  return "value";
}

sdk::Status WrongType(const std::string& label, const sdk::Value& raw,
                      const std::string& expected) {
  return sdk::Status::Error(Head(label, raw) + " has the wrong type: expected " + expected +
                            ", got " + TypeNameOf(raw));
}

std::optional<double> AsReal(const sdk::Value& raw) {
  if (auto* i = std::get_if<int64_t>(&raw)) return static_cast<double>(*i);
  if (auto* d = std::get_if<double>(&raw)) return *d;
  return std::nullopt;
}

// a list given as reals where vectors are expected (Python's [] arrives as an empty real list)
std::optional<std::vector<double>> AsRealList(const sdk::Value& raw) {
  if (auto* l = std::get_if<std::vector<double>>(&raw)) return *l;
  if (auto* l = std::get_if<std::vector<glm::dvec3>>(&raw); l && l->empty()) {
    return std::vector<double>{};
  }
  if (auto* v = std::get_if<glm::dvec2>(&raw)) return std::vector<double>{v->x, v->y};
  if (auto* v = std::get_if<glm::dvec3>(&raw)) return std::vector<double>{v->x, v->y, v->z};
  return std::nullopt;
}

sdk::Result<sdk::Value> CheckComponents(const ChoreoParamSpec& spec, const std::string& label,
                                        const sdk::Value& raw, const std::vector<double>& comps) {
  for (size_t i = 0; i < comps.size(); ++i) {
    if (!InRange(spec, comps[i])) {
      return sdk::Status::Error(Head(label, raw) + ": component " + std::to_string(i) + " = " +
                                sdk::FormatValue(comps[i]) + " is out of range " + RangeText(spec));
    }
  }
  return sdk::Value{};
}

}  // namespace

sdk::Result<sdk::Value> RowsValue(const std::vector<std::vector<double>>& rows) {
  bool all_three = true;
  for (const auto& r : rows) all_three = all_three && r.size() == 3;
  if (all_three) {
    std::vector<glm::dvec3> list;
    for (const auto& r : rows) list.emplace_back(r[0], r[1], r[2]);
    return sdk::Value{std::move(list)};
  }
  sdk::Grid grid;
  grid.rows = static_cast<uint32_t>(rows.size());
  grid.cols = rows.empty() ? 0 : static_cast<uint32_t>(rows[0].size());
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].size() != grid.cols) {
      return sdk::Status::Error("row " + std::to_string(i) + " has " +
                                std::to_string(rows[i].size()) + " numbers, row 0 has " +
                                std::to_string(grid.cols) +
                                " (a grid's rows must be equally long)");
    }
    grid.values.insert(grid.values.end(), rows[i].begin(), rows[i].end());
  }
  return sdk::Value{std::move(grid)};
}

sdk::Result<sdk::Value> ParseValueText(std::string_view text_in) {
  std::string text = Trim(text_in);
  if (text.empty()) return sdk::Value{std::string()};
  if (text == "true" || text == "True") return sdk::Value{true};
  if (text == "false" || text == "False") return sdk::Value{false};
  if (text == "None") return sdk::Value{};
  if (text[0] == '@') return sdk::Value{sdk::ObjectRef{.name = text.substr(1)}};
  if ((text[0] == '\'' || text[0] == '"') && text.size() >= 2 && text.back() == text[0]) {
    return sdk::Value{text.substr(1, text.size() - 2)};
  }
  sdk::Value number;
  if (ParseNumber(text, number)) return number;
  if (text[0] == '{') {
    // a dict, Python-style: {'key': value, ...}
    if (text.back() != '}') return sdk::Status::Error("unbalanced braces in '" + text + "'");
    sdk::Record record;
    for (const std::string& item :
         SplitTopLevel(std::string_view(text).substr(1, text.size() - 2))) {
      size_t colon = item.find(':');
      if (colon == std::string::npos) {
        return sdk::Status::Error("expected key: value, got '" + item + "' in '" + text + "'");
      }
      std::string key = Trim(std::string_view(item).substr(0, colon));
      if (key.size() >= 2 && (key[0] == '\'' || key[0] == '"') && key.back() == key[0]) {
        key = key.substr(1, key.size() - 2);
      }
      auto v = ParseValueText(std::string_view(item).substr(colon + 1));
      if (!v.ok()) return v.status();
      record.fields[key] = std::move(v).value();
    }
    return sdk::Value{std::move(record)};
  }
  if (text[0] == '(' || text[0] == '[') {
    char close = text[0] == '(' ? ')' : ']';
    if (text.back() != close) {
      return sdk::Status::Error("unbalanced brackets in '" + text + "'");
    }
    std::vector<std::string> parts = SplitTopLevel(std::string_view(text).substr(1, text.size() - 2));
    const bool nested = !parts.empty() && !parts[0].empty() &&
                        (parts[0][0] == '(' || parts[0][0] == '[' || parts[0][0] == '{');
    if (nested && parts[0][0] == '{') {
      // a list of dicts: records
      sdk::RecordList records;
      for (const std::string& p : parts) {
        auto v = ParseValueText(p);
        if (!v.ok()) return v.status();
        auto* r = std::get_if<sdk::Record>(&v.value());
        if (!r) return sdk::Status::Error("'" + p + "' in '" + text + "' is not a dict");
        records.push_back(std::move(*r));
      }
      return sdk::Value{std::move(records)};
    }
    if (nested) {
      std::vector<std::vector<double>> rows;
      for (const std::string& p : parts) {
        auto v = ParseValueText(p);
        if (!v.ok()) return v.status();
        if (auto* v3 = std::get_if<glm::dvec3>(&v.value())) {
          rows.push_back({v3->x, v3->y, v3->z});
        } else if (auto* v2 = std::get_if<glm::dvec2>(&v.value())) {
          rows.push_back({v2->x, v2->y});
        } else if (auto* comps = std::get_if<std::vector<double>>(&v.value())) {
          rows.push_back(*comps);
        } else {
          return sdk::Status::Error("'" + p + "' in '" + text + "' is not a list of numbers");
        }
      }
      auto value = RowsValue(rows);
      if (!value.ok()) return sdk::Status::Error(value.status().message() + " in '" + text + "'");
      return value;
    }
    std::vector<double> list;
    for (const std::string& p : parts) {
      sdk::Value n;
      if (!ParseNumber(p, n)) return sdk::Status::Error("'" + p + "' in '" + text + "' is not a number");
      list.push_back(*AsReal(n));
    }
    if (text[0] == '(' && list.size() == 3) return sdk::Value{glm::dvec3(list[0], list[1], list[2])};
    if (text[0] == '(' && list.size() == 2) return sdk::Value{glm::dvec2(list[0], list[1])};
    return sdk::Value{list};
  }
  return sdk::Value{text};
}

namespace {

sdk::Result<sdk::Value> ValidateAt(const ChoreoParamSpec& spec, const sdk::Value& raw,
                                   const std::string& label);

// the default of a schema entry, or of a record field, parsed and validated
sdk::Result<sdk::Value> DefaultAt(const ChoreoParamSpec& spec, const std::string& label) {
  if (spec.flags & CHOREO_PARAM_REQUIRED) {
    return sdk::Status::Error(label + " (" + sdk::ParamTypeName(spec.type) +
                              ") is required: " + (spec.doc ? spec.doc : ""));
  }
  sdk::Value raw;
  if (spec.flags & CHOREO_PARAM_NUMERIC_DEFAULT) {
    if (spec.type == CHOREO_PARAM_BOOL)
      raw = spec.default_number != 0.0;
    else if (spec.type == CHOREO_PARAM_INT)
      raw = static_cast<int64_t>(spec.default_number);
    else
      raw = spec.default_number;
  } else {
    auto parsed = ParseValueText(spec.default_text ? spec.default_text : "");
    if (!parsed.ok()) {
      return sdk::Status::Error("default of " + label +
                                " does not parse: " + parsed.status().message());
    }
    raw = parsed.value();
    // strings keep their text as written, whatever it looks like
    if (spec.type == CHOREO_PARAM_STRING || spec.type == CHOREO_PARAM_PATH ||
        spec.type == CHOREO_PARAM_ENUM || spec.type == CHOREO_PARAM_MOTION) {
      raw = std::string(spec.default_text ? spec.default_text : "");
    }
  }
  auto v = ValidateAt(spec, raw, label);
  if (!v.ok()) return sdk::Status::Error("invalid default: " + v.status().message());
  return v;
}

// a record's fields: unknown keys refused with the nearest field, missing ones defaulted
sdk::Result<sdk::Value> ValidateRecord(const ChoreoParamSpec& spec, const sdk::Record& raw,
                                       const std::string& label) {
  std::vector<std::string> names;
  for (uint32_t i = 0; i < spec.child_count; ++i) names.push_back(spec.children[i].name);
  for (const auto& [key, value] : raw.fields) {
    if (std::find(names.begin(), names.end(), key) != names.end()) continue;
    std::string msg = label + " has no field '" + key + "'";
    std::string nearest = NearestName(key, names);
    if (!nearest.empty()) {
      msg += "; did you mean '" + nearest + "'?";
    } else {
      msg += "; its fields are ";
      for (size_t i = 0; i < names.size(); ++i) msg += (i ? ", " : "") + names[i];
      if (names.empty()) msg += "(none)";
    }
    return sdk::Status::Error(msg);
  }
  sdk::Record out;
  for (uint32_t i = 0; i < spec.child_count; ++i) {
    const ChoreoParamSpec& field = spec.children[i];
    const std::string at = label + "." + field.name;
    auto it = raw.fields.find(field.name);
    auto v = it != raw.fields.end() ? ValidateAt(field, it->second, at) : DefaultAt(field, at);
    if (!v.ok()) return v.status();
    out.fields[field.name] = std::move(v).value();
  }
  return sdk::Value{std::move(out)};
}

// an empty list in whatever form a scene sends it ([] arrives as an empty real list)
bool IsEmptyList(const sdk::Value& raw) {
  if (auto* l = std::get_if<std::vector<double>>(&raw)) return l->empty();
  if (auto* l = std::get_if<std::vector<glm::dvec3>>(&raw)) return l->empty();
  if (auto* l = std::get_if<sdk::RecordList>(&raw)) return l->empty();
  if (auto* g = std::get_if<sdk::Grid>(&raw)) return g->rows == 0;
  return false;
}

sdk::Result<sdk::Value> ValidateAt(const ChoreoParamSpec& spec, const sdk::Value& raw,
                                   const std::string& label) {
  switch (spec.type) {
    case CHOREO_PARAM_REAL: {
      auto x = AsReal(raw);
      if (!x) return WrongType(label, raw, "a real number");
      if (!InRange(spec, *x)) {
        return sdk::Status::Error(Head(label, raw) + " is out of range " + RangeText(spec) +
                                  (spec.unit && *spec.unit && std::string(spec.unit) != "1"
                                       ? std::string(" (unit ") + spec.unit + ")"
                                       : std::string()));
      }
      return sdk::Value{*x};
    }
    case CHOREO_PARAM_INT: {
      int64_t i = 0;
      if (auto* pi = std::get_if<int64_t>(&raw)) {
        i = *pi;
      } else if (auto* pd = std::get_if<double>(&raw)) {
        if (*pd != std::floor(*pd)) return WrongType(label, raw, "an integer");
        i = static_cast<int64_t>(*pd);
      } else {
        return WrongType(label, raw, "an integer");
      }
      if (!InRange(spec, static_cast<double>(i))) {
        return sdk::Status::Error(Head(label, raw) + " is out of range " + RangeText(spec));
      }
      return sdk::Value{i};
    }
    case CHOREO_PARAM_BOOL:
      if (!std::holds_alternative<bool>(raw)) return WrongType(label, raw, "True or False");
      return raw;
    case CHOREO_PARAM_STRING:
    case CHOREO_PARAM_PATH:
      if (!std::holds_alternative<std::string>(raw)) return WrongType(label, raw, "a string");
      return raw;
    case CHOREO_PARAM_ENUM: {
      auto* s = std::get_if<std::string>(&raw);
      if (!s)
        return WrongType(label, raw, std::string("one of ") + (spec.choices ? spec.choices : ""));
      std::vector<std::string> choices = SplitChoices(spec.choices);
      for (const std::string& ch : choices) {
        if (ch == *s) return raw;
      }
      std::string msg = Head(label, raw) + " is not one of " + (spec.choices ? spec.choices : "");
      std::string nearest = NearestName(*s, choices);
      if (!nearest.empty()) msg += "; did you mean '" + nearest + "'?";
      return sdk::Status::Error(msg);
    }
    case CHOREO_PARAM_VEC2:
    case CHOREO_PARAM_VEC3: {
      const size_t n = spec.type == CHOREO_PARAM_VEC2 ? 2 : 3;
      auto comps = AsRealList(raw);
      if (!comps || comps->size() != n) {
        return WrongType(label, raw,
                         n == 2 ? "a 2-vector such as (0, 1)" : "a 3-vector such as (0, 0, 1)");
      }
      auto ok = CheckComponents(spec, label, raw, *comps);
      if (!ok.ok()) return ok.status();
      if (n == 2) return sdk::Value{glm::dvec2((*comps)[0], (*comps)[1])};
      return sdk::Value{glm::dvec3((*comps)[0], (*comps)[1], (*comps)[2])};
    }
    case CHOREO_PARAM_REAL_LIST: {
      auto comps = AsRealList(raw);
      if (!comps) return WrongType(label, raw, "a list of reals");
      auto ok = CheckComponents(spec, label, raw, *comps);
      if (!ok.ok()) return ok.status();
      return sdk::Value{*comps};
    }
    case CHOREO_PARAM_VEC3_LIST: {
      std::vector<glm::dvec3> list;
      if (auto* l = std::get_if<std::vector<glm::dvec3>>(&raw)) {
        list = *l;
      } else if (IsEmptyList(raw)) {
        list = {};
      } else {
        return WrongType(label, raw, "a list of 3-vectors");
      }
      for (const glm::dvec3& v : list) {
        auto ok = CheckComponents(spec, label, raw, {v.x, v.y, v.z});
        if (!ok.ok()) return ok.status();
      }
      return sdk::Value{list};
    }
    case CHOREO_PARAM_OBJECT:
      if (auto* r = std::get_if<sdk::ObjectRef>(&raw)) return sdk::Value{*r};
      if (auto* s = std::get_if<std::string>(&raw)) return sdk::Value{sdk::ObjectRef{.name = *s}};
      if (std::holds_alternative<std::monostate>(raw)) return sdk::Value{sdk::ObjectRef{}};
      return WrongType(label, raw, "an object handle or name");
    case CHOREO_PARAM_RECORD: {
      auto* r = std::get_if<sdk::Record>(&raw);
      if (!r) return WrongType(label, raw, "a dict of fields");
      return ValidateRecord(spec, *r, label);
    }
    case CHOREO_PARAM_RECORD_LIST: {
      sdk::RecordList given;
      if (auto* l = std::get_if<sdk::RecordList>(&raw)) {
        given = *l;
      } else if (!IsEmptyList(raw)) {
        return WrongType(label, raw, "a list of dicts");
      }
      if (!InExtent(spec.rows, given.size())) {
        return sdk::Status::Error(label + " has " + std::to_string(given.size()) +
                                  " records; expected " + ExtentText(spec.rows));
      }
      sdk::RecordList out;
      for (size_t i = 0; i < given.size(); ++i) {
        auto v = ValidateRecord(spec, given[i], label + "[" + std::to_string(i) + "]");
        if (!v.ok()) return v.status();
        out.push_back(std::get<sdk::Record>(std::move(v).value()));
      }
      return sdk::Value{std::move(out)};
    }
    case CHOREO_PARAM_GRID: {
      sdk::Grid grid;
      if (auto* g = std::get_if<sdk::Grid>(&raw)) {
        grid = *g;
      } else if (auto* l = std::get_if<std::vector<glm::dvec3>>(&raw)) {
        // rows three long arrive as 3-vectors
        grid.rows = static_cast<uint32_t>(l->size());
        grid.cols = l->empty() ? 0 : 3;
        for (const glm::dvec3& v : *l) grid.values.insert(grid.values.end(), {v.x, v.y, v.z});
      } else if (!IsEmptyList(raw)) {
        return WrongType(label, raw, "a grid (a list of equally long rows of numbers)");
      }
      if (!InExtent(spec.rows, grid.rows)) {
        return sdk::Status::Error(label + " has " + std::to_string(grid.rows) + " rows; expected " +
                                  ExtentText(spec.rows));
      }
      if (grid.rows > 0 && !InExtent(spec.cols, grid.cols)) {
        return sdk::Status::Error(label + " has " + std::to_string(grid.cols) +
                                  " columns; expected " + ExtentText(spec.cols));
      }
      for (uint32_t r = 0; r < grid.rows; ++r) {
        for (uint32_t c = 0; c < grid.cols; ++c) {
          const double x = grid.At(r, c);
          if (!InRange(spec, x)) {
            return sdk::Status::Error(label + "[" + std::to_string(r) + "][" + std::to_string(c) +
                                      "] = " + sdk::FormatValue(x) + " is out of range " +
                                      RangeText(spec));
          }
        }
      }
      return sdk::Value{std::move(grid)};
    }
    case CHOREO_PARAM_MOTION: {
      if (auto* m = std::get_if<sdk::MotionPtr>(&raw)) {
        if (*m) {
          if (sdk::Status s = (*m)->Check(); !s.ok()) {
            return sdk::Status::Error(label + ": " + s.message());
          }
        }
        return raw;
      }
      auto* path = std::get_if<std::string>(&raw);
      if (!path && !std::holds_alternative<std::monostate>(raw)) {
        return WrongType(label, raw, "a choreo.Motion or the path of a BVH file");
      }
      if (!path || path->empty()) return sdk::Value{sdk::MotionPtr{}};
      // a path is read with the defaults (centimetres, Y up); a file in other units goes
      // through choreo.read_bvh(path, scale=...) and is handed over as a Motion
      auto motion = sdk::ReadMotion(*path);
      if (!motion.ok()) {
        return sdk::Status::Error(label + " = '" + *path + "': " + motion.status().message());
      }
      return sdk::Value{
          sdk::MotionPtr(std::make_shared<const sdk::Motion>(std::move(motion).value()))};
    }
    case CHOREO_PARAM_TAGGED: {
      std::vector<std::string> tags;
      for (uint32_t i = 0; i < spec.child_count; ++i) tags.push_back(spec.children[i].name);
      std::string all;
      for (size_t i = 0; i < tags.size(); ++i) all += (i ? "|" : "") + tags[i];
      // {"circle": {...}}, a tag alone ("circle": its default), or an already tagged value
      std::string tag;
      const sdk::Value* body = nullptr;
      if (auto* t = std::get_if<sdk::Tagged>(&raw)) {
        tag = t->tag;
        if (!t->body.empty()) body = &t->body[0];
      } else if (auto* r = std::get_if<sdk::Record>(&raw); r && r->fields.size() == 1) {
        tag = r->fields.begin()->first;
        body = &r->fields.begin()->second;
      } else if (auto* s = std::get_if<std::string>(&raw)) {
        tag = *s;
      } else if (std::holds_alternative<std::vector<double>>(raw) ||
                 std::holds_alternative<std::vector<glm::dvec3>>(raw) ||
                 std::holds_alternative<sdk::Grid>(raw) ||
                 std::holds_alternative<sdk::RecordList>(raw)) {
        // a bare list is the value of the first alternative that takes a list (a path's
        // control points: path=[(0, 0), (1, 0), ...] for {'bspline': [...]})
        for (uint32_t i = 0; i < spec.child_count && tag.empty(); ++i) {
          const ChoreoParamType t = spec.children[i].type;
          if (t == CHOREO_PARAM_REAL_LIST || t == CHOREO_PARAM_VEC3_LIST ||
              t == CHOREO_PARAM_GRID || t == CHOREO_PARAM_RECORD_LIST) {
            tag = spec.children[i].name;
            body = &raw;
          }
        }
        if (tag.empty()) {
          return WrongType(label, raw, "a one-key dict {tag: value} with tag one of " + all);
        }
      } else {
        return WrongType(label, raw, "a one-key dict {tag: value} with tag one of " + all);
      }
      auto it = std::find(tags.begin(), tags.end(), tag);
      if (it == tags.end()) {
        std::string msg = label + " has the unknown tag '" + tag + "'; expected one of " + all;
        std::string nearest = NearestName(tag, tags);
        if (!nearest.empty()) msg += "; did you mean '" + nearest + "'?";
        return sdk::Status::Error(msg);
      }
      const ChoreoParamSpec& alt = spec.children[it - tags.begin()];
      const std::string at = label + "." + tag;
      auto v = body ? ValidateAt(alt, *body, at) : DefaultAt(alt, at);
      if (!v.ok()) return v.status();
      return sdk::Value{sdk::Tagged{tag, {std::move(v).value()}}};
    }
  }
  return sdk::Status::Error(label + " has an unknown type");
}

}  // namespace

sdk::Result<sdk::Value> ValidateValue(const ChoreoParamSpec& spec, const sdk::Value& raw) {
  return ValidateAt(spec, raw, Label(spec));
}

sdk::Result<sdk::Value> DefaultValue(const ChoreoParamSpec& spec) {
  return DefaultAt(spec, Label(spec));
}

sdk::Params ValidateParams(const ChoreoParamSpec* schema, uint32_t count,
                           const std::map<std::string, sdk::Value>& raw,
                           std::vector<std::string>& problems) {
  sdk::Params params;
  std::vector<std::string> names;
  for (uint32_t i = 0; i < count; ++i) names.push_back(schema[i].name);
  for (const auto& [key, value] : raw) {
    bool known = false;
    for (const std::string& n : names) known = known || n == key;
    if (known) continue;
    std::string msg = "unknown parameter '" + key + "'";
    std::string nearest = NearestName(key, names);
    if (!nearest.empty()) {
      msg += "; did you mean '" + nearest + "'?";
    } else {
      msg += "; valid parameters: ";
      for (size_t i = 0; i < names.size(); ++i) msg += (i ? ", " : "") + names[i];
      if (names.empty()) msg += "(none)";
    }
    problems.push_back(msg);
  }
  for (uint32_t i = 0; i < count; ++i) {
    const ChoreoParamSpec& spec = schema[i];
    auto it = raw.find(spec.name);
    auto v = it != raw.end() ? ValidateValue(spec, it->second) : DefaultValue(spec);
    if (v.ok()) {
      params.Set(spec.name, std::move(v).value());
    } else {
      problems.push_back(v.status().message());
    }
  }
  return params;
}

sdk::Result<std::map<std::string, sdk::Value>> ParseKeyValues(std::string_view text) {
  std::map<std::string, sdk::Value> out;
  std::string s(text);
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i >= s.size()) break;
    size_t eq = s.find('=', i);
    if (eq == std::string::npos) return sdk::Status::Error("expected key=value in '" + s + "'");
    std::string key = Trim(std::string_view(s).substr(i, eq - i));
    // a value runs to the next space outside brackets
    size_t j = eq + 1;
    int depth = 0;
    while (j < s.size() && (depth > 0 || !std::isspace(static_cast<unsigned char>(s[j])))) {
      if (s[j] == '(' || s[j] == '[') ++depth;
      if (s[j] == ')' || s[j] == ']') --depth;
      ++j;
    }
    auto v = ParseValueText(std::string_view(s).substr(eq + 1, j - eq - 1));
    if (!v.ok()) return v.status();
    out[key] = v.value();
    i = j;
  }
  return out;
}

}  // namespace choreo::core
