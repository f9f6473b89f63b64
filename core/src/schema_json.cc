// The JSON form of schemas and values (schema_json.h).
#include "choreo/core/schema_json.h"

#include <cmath>
#include <cstdio>

#include "choreo/core/param_validation.h"
#include "choreo/sdk/motion.h"

namespace choreo::core {

namespace {

bool IsNumeric(ChoreoParamType t) {
  return t == CHOREO_PARAM_REAL || t == CHOREO_PARAM_INT || t == CHOREO_PARAM_VEC2 ||
         t == CHOREO_PARAM_VEC3 || t == CHOREO_PARAM_REAL_LIST || t == CHOREO_PARAM_VEC3_LIST ||
         t == CHOREO_PARAM_GRID;
}

std::string ExtentJson(const ChoreoExtent& e) {
  return "{\"min\": " + std::to_string(e.min) +
         ", \"max\": " + (e.max == 0 ? std::string("null") : std::to_string(e.max)) + "}";
}

}  // namespace

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string JsonNumber(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  return buf;
}

std::string ValueJson(const sdk::Value& value) {
  struct V {
    std::string operator()(std::monostate) const { return "null"; }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return JsonNumber(d); }
    std::string operator()(const std::string& s) const { return JsonString(s); }
    std::string operator()(const glm::dvec2& x) const {
      return "[" + JsonNumber(x.x) + ", " + JsonNumber(x.y) + "]";
    }
    std::string operator()(const glm::dvec3& x) const {
      return "[" + JsonNumber(x.x) + ", " + JsonNumber(x.y) + ", " + JsonNumber(x.z) + "]";
    }
    std::string operator()(const std::vector<double>& x) const {
      std::string s = "[";
      for (size_t i = 0; i < x.size(); ++i) s += (i ? ", " : "") + JsonNumber(x[i]);
      return s + "]";
    }
    std::string operator()(const std::vector<glm::dvec3>& x) const {
      std::string s = "[";
      for (size_t i = 0; i < x.size(); ++i) s += (i ? ", " : "") + (*this)(x[i]);
      return s + "]";
    }
    std::string operator()(const sdk::ObjectRef& r) const {
      return r.name.empty() ? "null" : JsonString(r.name);
    }
    // a motion by its file: its frames are no schema text
    std::string operator()(const sdk::MotionPtr& m) const {
      return !m ? "null" : JsonString(m->source);
    }
    std::string operator()(const sdk::Record& r) const {
      std::string s = "{";
      bool first = true;
      for (const auto& [key, v] : r.fields) {
        s += (first ? "" : ", ") + JsonString(key) + ": " + std::visit(*this, v);
        first = false;
      }
      return s + "}";
    }
    std::string operator()(const sdk::RecordList& l) const {
      std::string s = "[";
      for (size_t i = 0; i < l.size(); ++i) s += (i ? ", " : "") + (*this)(l[i]);
      return s + "]";
    }
    std::string operator()(const sdk::Grid& g) const {
      std::string s = "[";
      for (uint32_t r = 0; r < g.rows; ++r) {
        s += r ? ", [" : "[";
        for (uint32_t c = 0; c < g.cols; ++c) s += (c ? ", " : "") + JsonNumber(g.At(r, c));
        s += "]";
      }
      return s + "]";
    }
    std::string operator()(const sdk::Tagged& t) const {
      return "{" + JsonString(t.tag) + ": " +
             (t.body.empty() ? std::string("null") : std::visit(*this, t.body[0])) + "}";
    }
  };
  return std::visit(V{}, value);
}

std::string ParamSpecJson(const ChoreoParamSpec& s) {
  std::string out = "{\"name\": " + JsonString(s.name) +
                    ", \"type\": " + JsonString(sdk::ParamTypeName(s.type)) +
                    ", \"unit\": " + JsonString(s.unit ? s.unit : "") +
                    ", \"doc\": " + JsonString(s.doc ? s.doc : "") +
                    ", \"live\": " + ((s.flags & CHOREO_PARAM_LIVE) ? "true" : "false") +
                    ", \"required\": " + ((s.flags & CHOREO_PARAM_REQUIRED) ? "true" : "false");
  if (IsNumeric(s.type))
    out += ", \"min\": " + JsonNumber(s.min) + ", \"max\": " + JsonNumber(s.max);
  if (s.type == CHOREO_PARAM_ENUM) {
    // the choices as an array, so no reader splits "a|b|c" itself
    out += ", \"choices\": [";
    const std::string all = s.choices ? s.choices : "";
    size_t at = 0;
    bool first = true;
    while (at <= all.size()) {
      size_t bar = all.find('|', at);
      if (bar == std::string::npos) bar = all.size();
      out += (first ? "" : ", ") + JsonString(all.substr(at, bar - at));
      first = false;
      at = bar + 1;
    }
    out += "]";
  }
  if (s.type == CHOREO_PARAM_OBJECT)
    out += ", \"object_kind\": " + JsonString(s.choices ? s.choices : "");
  if (s.type == CHOREO_PARAM_RECORD || s.type == CHOREO_PARAM_RECORD_LIST) {
    out += ", \"fields\": " + SchemaJson(s.children, s.child_count);
  }
  if (s.type == CHOREO_PARAM_TAGGED)
    out += ", \"alternatives\": " + SchemaJson(s.children, s.child_count);
  if (s.type == CHOREO_PARAM_RECORD_LIST) out += ", \"count\": " + ExtentJson(s.rows);
  if (s.type == CHOREO_PARAM_GRID) {
    out += ", \"rows\": " + ExtentJson(s.rows) + ", \"cols\": " + ExtentJson(s.cols);
  }
  auto d = DefaultValue(s);
  out += ", \"default\": " + (d.ok() ? ValueJson(d.value()) : std::string("null")) + "}";
  return out;
}

std::string SchemaJson(const ChoreoParamSpec* specs, uint32_t count) {
  std::string out = "[";
  for (uint32_t i = 0; i < count; ++i) out += (i ? ", " : "") + ParamSpecJson(specs[i]);
  return out + "]";
}

const char* KindName(ChoreoKind kind) {
  switch (kind) {
    case CHOREO_KIND_SIMULATOR:
      return "simulator";
    case CHOREO_KIND_INTEGRATOR:
      return "integrator";
    case CHOREO_KIND_CONTROLLER:
      return "controller";
    case CHOREO_KIND_ENVIRONMENT:
      return "environment";
    case CHOREO_KIND_MOTION_FILTER:
      return "motion_filter";
    case CHOREO_KIND_RENDERER:
      return "renderer";
  }
  return "unknown";
}

std::string FactoryJson(const FactoryInfo& f) {
  const ChoreoFactory& fac = *f.factory;
  auto optional = [](const char* text) { return text ? JsonString(text) : std::string("null"); };
  return "{\"id\": " + JsonString(f.id) + ", \"kind\": " + JsonString(KindName(fac.kind)) +
         ", \"plugin\": " + JsonString(f.plugin) +
         ", \"version\": " + JsonString(f.plugin_version) + ", \"file\": " + JsonString(f.file) +
         ", \"summary\": " + JsonString(fac.summary ? fac.summary : "") +
         ", \"params\": " + SchemaJson(fac.params, fac.param_count) +
         ", \"example\": " + optional(fac.example_params) +
         ", \"example_objects\": " + optional(fac.example_objects) + "}";
}

std::string FactoriesJson(const std::vector<const FactoryInfo*>& factories) {
  std::string out = "[";
  for (size_t i = 0; i < factories.size(); ++i)
    out += (i ? ",\n " : "") + FactoryJson(*factories[i]);
  return out + "]";
}

}  // namespace choreo::core
