// Out-of-line parts of the SDK: the assert handler, parameter accessors, version strings.
#include <cxxabi.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "choreo/sdk/assert.h"
#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/controller.h"
#include "choreo/sdk/environment.h"
#include "choreo/sdk/integrator.h"
#include "choreo/sdk/motion_filter.h"
#include "choreo/sdk/renderer.h"
#include "choreo/sdk/params.h"
#include "choreo/sdk/plugin_abi.h"
#include "choreo/sdk/version.h"
#include "choreo/sdk/viewer.h"

namespace choreo::sdk {

namespace {

void DefaultAssertHandler(const char* expression, const char* message, const char* file,
                          int line) {
  std::fprintf(stderr, "%s:%d: CHOREO_ASSERT(%s) failed: %s\n", file, line, expression, message);
  std::abort();
}

AssertHandler g_assert_handler = &DefaultAssertHandler;

std::string FormatReal(double x) {
  if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 1e15) {
    std::ostringstream s;
    s << static_cast<long long>(x);
    return s.str();
  }
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  // the shortest text that reads back to the same double
  for (int precision = 1; precision <= 17; ++precision) {
    char shorter[32];
    std::snprintf(shorter, sizeof(shorter), "%.*g", precision, x);
    if (std::strtod(shorter, nullptr) == x) return shorter;
  }
  return buf;
}

[[noreturn]] void WrongType(std::string_view name, const char* wanted) {
  std::string msg = "parameter '" + std::string(name) + "' is not of type " + wanted;
  AssertFailed("param type", msg.c_str(), __FILE__, __LINE__);
  std::abort();
}

template <class T>
const T& GetAs(const Params& p, std::string_view name, const char* wanted) {
  const Value& v = p.Get(name);
  if (const T* x = std::get_if<T>(&v)) return *x;
  WrongType(name, wanted);
}

}  // namespace

AssertHandler SetAssertHandler(AssertHandler handler) {
  AssertHandler previous = g_assert_handler;
  g_assert_handler = handler ? handler : &DefaultAssertHandler;
  return previous;
}

void AssertFailed(const char* expression, const char* message, const char* file, int line) {
  g_assert_handler(expression, message, file, line);
}

const char* ParamTypeName(ChoreoParamType type) {
  switch (type) {
    case CHOREO_PARAM_REAL: return "real";
    case CHOREO_PARAM_INT: return "int";
    case CHOREO_PARAM_BOOL: return "bool";
    case CHOREO_PARAM_STRING: return "string";
    case CHOREO_PARAM_ENUM: return "enum";
    case CHOREO_PARAM_PATH: return "path";
    case CHOREO_PARAM_VEC2: return "vec2";
    case CHOREO_PARAM_VEC3: return "vec3";
    case CHOREO_PARAM_REAL_LIST: return "real_list";
    case CHOREO_PARAM_VEC3_LIST: return "vec3_list";
    case CHOREO_PARAM_OBJECT: return "object";
    case CHOREO_PARAM_RECORD: return "record";
    case CHOREO_PARAM_RECORD_LIST: return "record_list";
    case CHOREO_PARAM_GRID: return "grid";
    case CHOREO_PARAM_TAGGED: return "tagged";
  }
  return "unknown";
}

std::string FormatValue(const Value& value) {
  struct Visitor {
    std::string operator()(std::monostate) const { return "None"; }
    std::string operator()(bool b) const { return b ? "True" : "False"; }
    std::string operator()(int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return FormatReal(d); }
    std::string operator()(const std::string& s) const { return "'" + s + "'"; }
    std::string operator()(const glm::dvec2& v) const {
      return "(" + FormatReal(v.x) + ", " + FormatReal(v.y) + ")";
    }
    std::string operator()(const glm::dvec3& v) const {
      return "(" + FormatReal(v.x) + ", " + FormatReal(v.y) + ", " + FormatReal(v.z) + ")";
    }
    std::string operator()(const std::vector<double>& v) const {
      std::string s = "[";
      for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + FormatReal(v[i]);
      return s + "]";
    }
    std::string operator()(const std::vector<glm::dvec3>& v) const {
      std::string s = "[";
      for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + (*this)(v[i]);
      return s + "]";
    }
    std::string operator()(const ObjectRef& r) const {
      return r.name.empty() ? "None" : "'" + r.name + "'";
    }
    // records and tags as Python dicts, grids as lists of rows
    std::string operator()(const Record& r) const {
      std::string s = "{";
      bool first = true;
      for (const auto& [key, value] : r.fields) {
        s += (first ? "'" : ", '") + key + "': " + std::visit(*this, value);
        first = false;
      }
      return s + "}";
    }
    std::string operator()(const RecordList& l) const {
      std::string s = "[";
      for (size_t i = 0; i < l.size(); ++i) s += (i ? ", " : "") + (*this)(l[i]);
      return s + "]";
    }
    std::string operator()(const Grid& g) const {
      std::string s = "[";
      for (uint32_t r = 0; r < g.rows; ++r) {
        s += r ? ", [" : "[";
        for (uint32_t c = 0; c < g.cols; ++c) s += (c ? ", " : "") + FormatReal(g.At(r, c));
        s += "]";
      }
      return s + "]";
    }
    std::string operator()(const Tagged& t) const {
      return "{'" + t.tag + "': " + (t.body.empty() ? "None" : std::visit(*this, t.body[0])) + "}";
    }
  };
  return std::visit(Visitor{}, value);
}

const Value& Params::Get(std::string_view name) const {
  auto it = values_.find(name);
  if (it == values_.end()) {
    std::string msg = "no parameter '" + std::string(name) + "' in this object's schema";
    AssertFailed("Params::Get", msg.c_str(), __FILE__, __LINE__);
    std::abort();
  }
  return it->second;
}

double Params::Real(std::string_view name) const { return GetAs<double>(*this, name, "real"); }
int64_t Params::Int(std::string_view name) const { return GetAs<int64_t>(*this, name, "int"); }
bool Params::Bool(std::string_view name) const { return GetAs<bool>(*this, name, "bool"); }
const std::string& Params::String(std::string_view name) const {
  return GetAs<std::string>(*this, name, "string");
}
glm::dvec2 Params::Vec2(std::string_view name) const {
  return GetAs<glm::dvec2>(*this, name, "vec2");
}
glm::dvec3 Params::Vec3(std::string_view name) const {
  return GetAs<glm::dvec3>(*this, name, "vec3");
}
const std::vector<double>& Params::RealList(std::string_view name) const {
  return GetAs<std::vector<double>>(*this, name, "real_list");
}
const std::vector<glm::dvec3>& Params::Vec3List(std::string_view name) const {
  return GetAs<std::vector<glm::dvec3>>(*this, name, "vec3_list");
}
const ObjectRef& Params::Object(std::string_view name) const {
  return GetAs<ObjectRef>(*this, name, "object");
}

const Record& Params::RecordValue(std::string_view name) const {
  return GetAs<Record>(*this, name, "record");
}
const RecordList& Params::Records(std::string_view name) const {
  return GetAs<RecordList>(*this, name, "record_list");
}
const Grid& Params::GridValue(std::string_view name) const {
  return GetAs<Grid>(*this, name, "grid");
}
const Tagged& Params::TaggedValue(std::string_view name) const {
  return GetAs<Tagged>(*this, name, "tagged");
}

const Value& Record::Get(std::string_view name) const {
  auto it = fields.find(name);
  if (it == fields.end()) {
    std::string msg = "no field '" + std::string(name) + "' in this record";
    AssertFailed("Record::Get", msg.c_str(), __FILE__, __LINE__);
    std::abort();
  }
  return it->second;
}

const Value& Tagged::value() const {
  if (body.empty()) {
    std::string msg = "tagged value '" + tag + "' holds no value";
    AssertFailed("Tagged::value", msg.c_str(), __FILE__, __LINE__);
    std::abort();
  }
  return body[0];
}

namespace {
std::string Demangled(const char* name) {
  int status = 0;
  char* readable = abi::__cxa_demangle(name, nullptr, nullptr, &status);
  std::string out = status == 0 && readable ? readable : name;
  std::free(readable);
  return out;
}
}  // namespace

std::string WrongAbilityMessage(AbilityId id, const Ability& found, const std::type_info& expected) {
  // typeid of a polymorphic reference is the object's dynamic type: the plugin's class
  return "ability '" + std::string(id) + "': the object (a " + Demangled(typeid(found).name()) +
         ") returned an interface that is not a " + Demangled(expected.name()) +
         " (a bug in its FindAbility; it should return static_cast<" + Demangled(expected.name()) +
         "*>(this))";
}

const char* SdkVersion() { return CHOREO_SDK_VERSION; }
const char* BuildConfiguration() { return CHOREO_BUILD_CONFIGURATION; }
unsigned long long SdkBuildTag() { return CHOREO_BUILD_TAG; }

}  // namespace choreo::sdk

// ---- key functions: vtables and type information live once, in libchoreo_sdk.so ----

namespace choreo::sdk {
PrepareContext::~PrepareContext() = default;
WorldAccess::~WorldAccess() = default;
Ability::~Ability() = default;
CharacterAbility::~CharacterAbility() = default;
Object::~Object() = default;
Simulator::~Simulator() = default;
Integrator::~Integrator() = default;
Controller::~Controller() = default;
Environment::~Environment() = default;
MotionFilter::~MotionFilter() = default;
FilterContext::~FilterContext() = default;
Renderer::~Renderer() = default;
Host::~Host() = default;
GeometryService::~GeometryService() = default;
ViewerSession::~ViewerSession() = default;
InteractiveViewer::~InteractiveViewer() = default;
PickTarget::~PickTarget() = default;
}  // namespace choreo::sdk
