// What a plugin's plugin.cc includes: MakeFactory<T>() and CHOREO_PLUGIN(), which generate the C
// ABI (plugin_abi.h) so plugin authors never write it by hand (STYLE.md §2).
#pragma once

#include <cstdio>
#include <cstring>
#include <exception>
#include <type_traits>

#include "choreo/sdk/controller.h"
#include "choreo/sdk/environment.h"
#include "choreo/sdk/integrator.h"
#include "choreo/sdk/motion_filter.h"
#include "choreo/sdk/plugin_abi.h"
#include "choreo/sdk/renderer.h"
#include "choreo/sdk/settings.h"
#include "choreo/sdk/simulator.h"

namespace choreo::sdk {

namespace detail {

// the kind and base type of a concrete object type, from its base class
template <class T>
constexpr ChoreoKind KindOf() {
  if constexpr (std::is_base_of_v<Integrator, T>) return CHOREO_KIND_INTEGRATOR;
  else if constexpr (std::is_base_of_v<Simulator, T>) return CHOREO_KIND_SIMULATOR;
  else if constexpr (std::is_base_of_v<Controller, T>) return CHOREO_KIND_CONTROLLER;
  else if constexpr (std::is_base_of_v<Environment, T>) return CHOREO_KIND_ENVIRONMENT;
  else if constexpr (std::is_base_of_v<MotionFilter, T>) return CHOREO_KIND_MOTION_FILTER;
  else if constexpr (std::is_base_of_v<Renderer, T>) return CHOREO_KIND_RENDERER;
  else static_assert(sizeof(T) == 0, "T must derive from one of the six sdk kind interfaces");
}

inline void WriteStatus(ChoreoStatus* status, int code, const char* message) {
  if (!status) return;
  status->code = code;
  std::snprintf(status->message, sizeof(status->message), "%s", message);
}

// a type that declares its parameters as a settings struct (settings.h)
template <class T>
concept HasSettings = requires { typename T::Settings; };

// the defaults of T's settings: T::Defaults() (a preset) when declared, else the struct's own
template <class T>
typename T::Settings DefaultsOf() {
  if constexpr (requires { T::Defaults(); }) {
    return T::Defaults();
  } else {
    return typename T::Settings{};
  }
}

// the schema of T's factory, built once and kept while the plugin is loaded
template <class T>
const Schema& StoredSchema() {
  static const Schema schema = SchemaOf<typename T::Settings>(DefaultsOf<T>());
  return schema;
}

// builds T from its settings when it takes them, else from the parameters themselves
template <class T>
Object* Construct(const Params& params, Host& host) {
  if constexpr (HasSettings<T>) {
    if constexpr (std::is_constructible_v<T, const typename T::Settings&, Host&>) {
      return new T(Read(params, DefaultsOf<T>()), host);
    } else {
      return new T(params, host);
    }
  } else {
    return new T(params, host);
  }
}

// create: builds T from validated parameters; no exception crosses the boundary
template <class T>
void* Create(const ChoreoCreateArgs* args, ChoreoStatus* status) {
  try {
    const auto& params = *static_cast<const Params*>(args->params);
    auto& host = *static_cast<Host*>(args->host);
    Object* object = Construct<T>(params, host);
    WriteStatus(status, 0, "");
    return object;
  } catch (const std::exception& e) {
    WriteStatus(status, 1, e.what());
  } catch (...) {
    WriteStatus(status, 1, "unknown exception (not derived from std::exception)");
  }
  return nullptr;
}

template <class T>
void Destroy(void* instance) {
  delete static_cast<Object*>(instance);
}

}  // namespace detail

/// A factory for `T`, which must derive from one kind interface. The usual form: `T::Settings` is
/// a settings struct with a field table (settings.h); the schema follows from it, with the
/// defaults of `T::Defaults()` when T declares that (a preset) or of a default-constructed
/// struct, and `T` is built from `(const Settings&, sdk::Host&)` (or from `(const sdk::Params&,
/// sdk::Host&)` if it has no such constructor). A type without `Settings` has no parameters.
/// Throw sdk::Error from the constructor to refuse bad input (rules across fields only: the
/// kernel has checked each value against the schema). `create` returns the object as
/// `sdk::Object*` (the kernel casts to the kind's base with dynamic_cast, valid because type
/// information lives once, in libchoreo_sdk.so). `example_params` and `example_objects` are the
/// example configuration of plugin_abi.h.
template <class T>
ChoreoFactory MakeFactory(const char* name, const char* summary,
                          const char* example_params = nullptr,
                          const char* example_objects = nullptr) {
  const ParamSpec* params = nullptr;
  uint32_t count = 0;
  if constexpr (detail::HasSettings<T>) {
    params = detail::StoredSchema<T>().data();
    count = detail::StoredSchema<T>().size();
  }
  return {name,    detail::KindOf<T>(), params,          count,
          summary, example_params,      example_objects, &detail::Create<T>,
          &detail::Destroy<T>};
}

/// A factory for `T` with a hand-written schema array (`T` built from `(const sdk::Params&,
/// sdk::Host&)`). Prefer a settings struct (above): there the schema, the reader and the
/// defaults are one declaration.
template <class T, size_t N>
constexpr ChoreoFactory MakeFactory(const char* name, const ParamSpec (&params)[N],
                                    const char* summary, const char* example_params = nullptr,
                                    const char* example_objects = nullptr) {
  return {name,           detail::KindOf<T>(), params, static_cast<uint32_t>(N),
          summary,        example_params,      example_objects, &detail::Create<T>,
          &detail::Destroy<T>};
}

}  // namespace choreo::sdk

/// Emits the plugin's entry point. Stamps CHOREO_ABI_VERSION and CHOREO_BUILD_TAG from the headers
/// the plugin was compiled with, so the host can reject a mismatch and say why.
#define CHOREO_PLUGIN(plugin_name, plugin_version, ...)                                     \
  extern "C" CHOREO_EXPORT const ChoreoPluginDescriptor* choreo_plugin_entry(void) {        \
    static const ChoreoFactory kFactories[] = {__VA_ARGS__};                                \
    static const ChoreoPluginDescriptor kDescriptor = {                                     \
        CHOREO_ABI_VERSION, static_cast<uint32_t>(sizeof(ChoreoPluginDescriptor)),          \
        static_cast<uint64_t>(CHOREO_BUILD_TAG), plugin_name, plugin_version, kFactories,    \
        static_cast<uint32_t>(sizeof(kFactories) / sizeof(kFactories[0]))};                 \
    return &kDescriptor;                                                                    \
  }
