// Scene value parsing and schema validation.
#include "choreo/core/param_validation.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "choreo/core/plugin_registry.h"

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
    if (c == '(' || c == '[') ++depth;
    if (c == ')' || c == ']') --depth;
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

std::string Head(const ChoreoParamSpec& spec, const sdk::Value& raw) {
  return "parameter '" + std::string(spec.name) + "' = " + sdk::FormatValue(raw);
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
  }
  return "value";
}

sdk::Status WrongType(const ChoreoParamSpec& spec, const sdk::Value& raw, const char* expected) {
  return sdk::Status::Error(Head(spec, raw) + " has the wrong type: expected " + expected +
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

sdk::Result<sdk::Value> CheckComponents(const ChoreoParamSpec& spec, const sdk::Value& raw,
                                        const std::vector<double>& comps) {
  for (size_t i = 0; i < comps.size(); ++i) {
    if (!InRange(spec, comps[i])) {
      return sdk::Status::Error(Head(spec, raw) + ": component " + std::to_string(i) + " = " +
                                sdk::FormatValue(comps[i]) + " is out of range " + RangeText(spec));
    }
  }
  return sdk::Value{};
}

}  // namespace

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
  if (text[0] == '(' || text[0] == '[') {
    char close = text[0] == '(' ? ')' : ']';
    if (text.back() != close) {
      return sdk::Status::Error("unbalanced brackets in '" + text + "'");
    }
    std::vector<std::string> parts = SplitTopLevel(std::string_view(text).substr(1, text.size() - 2));
    bool nested = !parts.empty() && !parts[0].empty() && (parts[0][0] == '(' || parts[0][0] == '[');
    if (nested) {
      std::vector<glm::dvec3> list;
      for (const std::string& p : parts) {
        auto v = ParseValueText(p);
        if (!v.ok()) return v.status();
        auto* comps = std::get_if<std::vector<double>>(&v.value());
        glm::dvec3 x;
        if (auto* v3 = std::get_if<glm::dvec3>(&v.value())) {
          x = *v3;
        } else if (comps && comps->size() == 3) {
          x = {(*comps)[0], (*comps)[1], (*comps)[2]};
        } else {
          return sdk::Status::Error("'" + p + "' in '" + text + "' is not a 3-vector");
        }
        list.push_back(x);
      }
      return sdk::Value{list};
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

sdk::Result<sdk::Value> ValidateValue(const ChoreoParamSpec& spec, const sdk::Value& raw) {
  switch (spec.type) {
    case CHOREO_PARAM_REAL: {
      auto x = AsReal(raw);
      if (!x) return WrongType(spec, raw, "a real number");
      if (!InRange(spec, *x)) {
        return sdk::Status::Error(Head(spec, raw) + " is out of range " + RangeText(spec) +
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
        if (*pd != std::floor(*pd)) return WrongType(spec, raw, "an integer");
        i = static_cast<int64_t>(*pd);
      } else {
        return WrongType(spec, raw, "an integer");
      }
      if (!InRange(spec, static_cast<double>(i))) {
        return sdk::Status::Error(Head(spec, raw) + " is out of range " + RangeText(spec));
      }
      return sdk::Value{i};
    }
    case CHOREO_PARAM_BOOL:
      if (!std::holds_alternative<bool>(raw)) return WrongType(spec, raw, "True or False");
      return raw;
    case CHOREO_PARAM_STRING:
    case CHOREO_PARAM_PATH:
      if (!std::holds_alternative<std::string>(raw)) return WrongType(spec, raw, "a string");
      return raw;
    case CHOREO_PARAM_ENUM: {
      auto* s = std::get_if<std::string>(&raw);
      if (!s) return WrongType(spec, raw, std::string("one of ").append(spec.choices).c_str());
      std::vector<std::string> choices;
      std::stringstream in(spec.choices ? spec.choices : "");
      std::string c;
      while (std::getline(in, c, '|')) choices.push_back(c);
      for (const std::string& ch : choices) {
        if (ch == *s) return raw;
      }
      std::string msg = Head(spec, raw) + " is not one of " + (spec.choices ? spec.choices : "");
      std::string nearest = NearestName(*s, choices);
      if (!nearest.empty()) msg += "; did you mean '" + nearest + "'?";
      return sdk::Status::Error(msg);
    }
    case CHOREO_PARAM_VEC2:
    case CHOREO_PARAM_VEC3: {
      const size_t n = spec.type == CHOREO_PARAM_VEC2 ? 2 : 3;
      auto comps = AsRealList(raw);
      if (!comps || comps->size() != n) {
        return WrongType(spec, raw, n == 2 ? "a 2-vector such as (0, 1)" : "a 3-vector such as (0, 0, 1)");
      }
      auto ok = CheckComponents(spec, raw, *comps);
      if (!ok.ok()) return ok.status();
      if (n == 2) return sdk::Value{glm::dvec2((*comps)[0], (*comps)[1])};
      return sdk::Value{glm::dvec3((*comps)[0], (*comps)[1], (*comps)[2])};
    }
    case CHOREO_PARAM_REAL_LIST: {
      auto comps = AsRealList(raw);
      if (!comps) return WrongType(spec, raw, "a list of reals");
      auto ok = CheckComponents(spec, raw, *comps);
      if (!ok.ok()) return ok.status();
      return sdk::Value{*comps};
    }
    case CHOREO_PARAM_VEC3_LIST: {
      std::vector<glm::dvec3> list;
      if (auto* l = std::get_if<std::vector<glm::dvec3>>(&raw)) {
        list = *l;
      } else if (auto* l2 = std::get_if<std::vector<double>>(&raw); l2 && l2->empty()) {
        list = {};
      } else {
        return WrongType(spec, raw, "a list of 3-vectors");
      }
      for (const glm::dvec3& v : list) {
        auto ok = CheckComponents(spec, raw, {v.x, v.y, v.z});
        if (!ok.ok()) return ok.status();
      }
      return sdk::Value{list};
    }
    case CHOREO_PARAM_OBJECT:
      if (auto* r = std::get_if<sdk::ObjectRef>(&raw)) return sdk::Value{*r};
      if (auto* s = std::get_if<std::string>(&raw)) return sdk::Value{sdk::ObjectRef{.name = *s}};
      if (std::holds_alternative<std::monostate>(raw)) return sdk::Value{sdk::ObjectRef{}};
      return WrongType(spec, raw, "an object handle or name");
  }
  return sdk::Status::Error("parameter '" + std::string(spec.name) + "' has an unknown type");
}

sdk::Result<sdk::Value> DefaultValue(const ChoreoParamSpec& spec) {
  if (spec.flags & CHOREO_PARAM_REQUIRED) {
    return sdk::Status::Error("parameter '" + std::string(spec.name) + "' (" +
                              sdk::ParamTypeName(spec.type) + ") is required: " + spec.doc);
  }
  sdk::Value raw;
  if (spec.flags & CHOREO_PARAM_NUMERIC_DEFAULT) {
    if (spec.type == CHOREO_PARAM_BOOL) raw = spec.default_number != 0.0;
    else if (spec.type == CHOREO_PARAM_INT) raw = static_cast<int64_t>(spec.default_number);
    else raw = spec.default_number;
  } else {
    auto parsed = ParseValueText(spec.default_text ? spec.default_text : "");
    if (!parsed.ok()) {
      return sdk::Status::Error("default of parameter '" + std::string(spec.name) +
                                "' does not parse: " + parsed.status().message());
    }
    raw = parsed.value();
    // strings keep their text as written, whatever it looks like
    if (spec.type == CHOREO_PARAM_STRING || spec.type == CHOREO_PARAM_PATH ||
        spec.type == CHOREO_PARAM_ENUM) {
      raw = std::string(spec.default_text ? spec.default_text : "");
    }
  }
  auto v = ValidateValue(spec, raw);
  if (!v.ok()) return sdk::Status::Error("invalid default: " + v.status().message());
  return v;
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
