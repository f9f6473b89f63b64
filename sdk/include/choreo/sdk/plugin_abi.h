/* The plain-C plugin ABI: one entry point returning a versioned descriptor.
 *
 * The frozen prefix (abi_version, struct_size, build_tag) never moves, so any host can read it and
 * explain a rejection. Fields after the prefix only ever grow. The objects a factory creates are C++
 * interfaces (sdk/include/choreo/sdk/object.h and the kind headers); the build tag proves host and
 * plugin share one compiler family and standard library. */
#pragma once

#include <stddef.h>
#include <stdint.h>
#ifdef __cplusplus
#include <cstddef>  /* defines the standard library's identification macros the build tag reads */
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** Bumped on any incompatible change of this header or of the C++ interfaces in sdk/. */
#ifndef CHOREO_ABI_VERSION
#define CHOREO_ABI_VERSION 5u
#endif

/* Build tag bits: what must agree between host and plugin for C++ objects to cross. */
#define CHOREO_TAG_STDLIB_LIBSTDCXX 0x1ull  /* libstdc++ (else libc++ or other) */
#define CHOREO_TAG_CXX11_ABI 0x2ull         /* _GLIBCXX_USE_CXX11_ABI=1 strings and lists */
#define CHOREO_TAG_ASSERTS 0x4ull           /* CHOREO_ASSERT enabled */
#define CHOREO_TAG_SCALAR_DOUBLE 0x8ull     /* sdk reals are double */
#define CHOREO_TAG_POINTER_64 0x10ull       /* 64-bit pointers */

#if defined(__GLIBCXX__) || defined(__GLIBCPP__)
#define CHOREO_TAG_STDLIB_ CHOREO_TAG_STDLIB_LIBSTDCXX
#else
#define CHOREO_TAG_STDLIB_ 0ull
#endif
#if defined(_GLIBCXX_USE_CXX11_ABI) && _GLIBCXX_USE_CXX11_ABI
#define CHOREO_TAG_CXX11_ABI_ CHOREO_TAG_CXX11_ABI
#else
#define CHOREO_TAG_CXX11_ABI_ 0ull
#endif
#if defined(CHOREO_ENABLE_ASSERTS)
#define CHOREO_TAG_ASSERTS_ CHOREO_TAG_ASSERTS
#else
#define CHOREO_TAG_ASSERTS_ 0ull
#endif
#if UINTPTR_MAX == 0xffffffffffffffffu
#define CHOREO_TAG_POINTER_ CHOREO_TAG_POINTER_64
#else
#define CHOREO_TAG_POINTER_ 0ull
#endif

/** The build tag of the translation unit that expands it (C++ only: needs the standard library). */
#define CHOREO_BUILD_TAG                                                              \
  (CHOREO_TAG_STDLIB_ | CHOREO_TAG_CXX11_ABI_ | CHOREO_TAG_ASSERTS_ |                 \
   CHOREO_TAG_SCALAR_DOUBLE | CHOREO_TAG_POINTER_)

#if defined(_WIN32)
#define CHOREO_EXPORT __declspec(dllexport)
#else
#define CHOREO_EXPORT __attribute__((visibility("default")))
#endif

/** The six kinds of plugin object (DESIGN.md §2). */
typedef enum ChoreoKind {
  CHOREO_KIND_SIMULATOR = 0,
  CHOREO_KIND_INTEGRATOR = 1,
  CHOREO_KIND_CONTROLLER = 2,
  CHOREO_KIND_ENVIRONMENT = 3,
  CHOREO_KIND_MOTION_FILTER = 4,
  CHOREO_KIND_RENDERER = 5
} ChoreoKind;

/** Parameter value types. */
typedef enum ChoreoParamType {
  CHOREO_PARAM_REAL = 0,
  CHOREO_PARAM_INT = 1,
  CHOREO_PARAM_BOOL = 2,
  CHOREO_PARAM_STRING = 3,
  CHOREO_PARAM_ENUM = 4,
  CHOREO_PARAM_PATH = 5,
  CHOREO_PARAM_VEC2 = 6,
  CHOREO_PARAM_VEC3 = 7,
  CHOREO_PARAM_REAL_LIST = 8,
  CHOREO_PARAM_VEC3_LIST = 9,
  CHOREO_PARAM_OBJECT = 10,
  CHOREO_PARAM_RECORD = 11,      /* one record: named, typed fields (`children`) */
  CHOREO_PARAM_RECORD_LIST = 12, /* a list of records (keyframes, poses, control points) */
  CHOREO_PARAM_GRID = 13,        /* a 2-D array of reals, row-major; shape in `rows` and `cols` */
  CHOREO_PARAM_TAGGED = 14,      /* one of several named shapes (`children`: one per tag) */
  CHOREO_PARAM_MOTION = 15       /* an sdk::Motion: a choreo.Motion, or the path of a BVH file */
} ChoreoParamType;

/** The parameter may change while the world runs (applied between steps). */
#define CHOREO_PARAM_LIVE 0x1u
/** The parameter has no default; a scene must give it. */
#define CHOREO_PARAM_REQUIRED 0x2u
/** The numeric default is in `default_number` (REAL, INT, BOOL); otherwise in `default_text`. */
#define CHOREO_PARAM_NUMERIC_DEFAULT 0x4u

/** A count allowed for a list's records or a grid's rows or columns: inclusive, `max` 0 = no upper
 * limit; `min == max` fixes it. */
typedef struct ChoreoExtent {
  uint32_t min, max;
} ChoreoExtent;

/** One parameter of a factory's schema. */
typedef struct ChoreoParamSpec {
  const char* name;         /* snake_case; the unit goes in `unit`, never in the name */
  ChoreoParamType type;     /* value type */
  const char* unit;         /* SI: "N/m", "s", "rad"; "1" when dimensionless; "" for non-numeric */
  double min, max;          /* inclusive bounds for numeric types (per component for vectors) */
  double default_number;    /* the default when CHOREO_PARAM_NUMERIC_DEFAULT is set */
  const char* default_text; /* the default, parsed like a scene value; NULL if numeric or required */
  const char* choices;      /* ENUM: "a|b|c"; OBJECT: the kind expected ("simulator") or "" */
  const char* doc;          /* one sentence, printed by `choreo plugins --describe` */
  uint32_t flags;           /* CHOREO_PARAM_LIVE | CHOREO_PARAM_REQUIRED | ... */
  /* RECORD, RECORD_LIST: the fields of a record (scalar and vector types, each with its own
   * bounds and default); TAGGED: one entry per alternative, its name the tag and its type the
   * shape (a RECORD for `{"circle": {...}}`, a VEC3_LIST for `{"polyline": [...]}`). The array
   * lives as long as the schema. NULL and 0 for other types. */
  const struct ChoreoParamSpec* children;
  uint32_t child_count;
  ChoreoExtent rows;        /* RECORD_LIST: number of records; GRID: rows */
  ChoreoExtent cols;        /* GRID: columns */
} ChoreoParamSpec;

/** The result of a call across the boundary: code 0 is success, message is NUL-terminated. */
typedef struct ChoreoStatus {
  int32_t code;
  char message[2048];
} ChoreoStatus;

/** What `create` receives. The pointers are C++ objects owned by the host, valid during the call
 * (the host pointer for the object's whole life). */
typedef struct ChoreoCreateArgs {
  uint32_t struct_size;     /* sizeof(ChoreoCreateArgs) as the host saw it */
  const void* params;       /* const choreo::sdk::Params*: validated, defaults filled in */
  void* host;               /* choreo::sdk::Host*: services for this object */
  const char* object_name;  /* the scene's name for the object */
} ChoreoCreateArgs;

/** One constructible type. The full id is "<plugin name>.<factory name>". */
typedef struct ChoreoFactory {
  const char* name;                 /* "snake" */
  ChoreoKind kind;                  /* what `create` returns: the kind's sdk base pointer */
  const ChoreoParamSpec* params;    /* the schema */
  uint32_t param_count;
  const char* summary;              /* one line for `choreo plugins` */
  /* An example configuration, for factories with required parameters (conformance, --describe):
   * `example_params` is "key=value key=value" (values in scene-value syntax, "@name" for an
   * object); `example_objects` is ";"-separated "name=type.id key=value ..." for the objects it
   * references. Either may be NULL. */
  const char* example_params;
  const char* example_objects;
  void* (*create)(const ChoreoCreateArgs* args, ChoreoStatus* status);
  void (*destroy)(void* instance);
} ChoreoFactory;

/** What the entry point returns. */
typedef struct ChoreoPluginDescriptor {
  uint32_t abi_version;  /* frozen prefix: these three fields never move */
  uint32_t struct_size;  /* sizeof(ChoreoPluginDescriptor) as the plugin saw it */
  uint64_t build_tag;    /* CHOREO_BUILD_TAG of the plugin's compilation */
  const char* name;      /* "choreo.spring_mesh"; fields after the prefix only ever grow */
  const char* version;   /* the plugin's own semver */
  const ChoreoFactory* factories;
  uint32_t factory_count;
} ChoreoPluginDescriptor;

/** The one symbol every plugin exports. */
typedef const ChoreoPluginDescriptor* (*ChoreoPluginEntryFn)(void);
#define CHOREO_PLUGIN_ENTRY_SYMBOL "choreo_plugin_entry"

#ifdef __cplusplus
}
#endif
