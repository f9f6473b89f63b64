// Assertions for programmer errors and broken invariants (STYLE.md §5).
#pragma once

#include "choreo/sdk/export.h"

namespace choreo::sdk {

/// Called when a CHOREO_ASSERT fails. The default prints the location and message to stderr and
/// aborts. Replaceable (tests install a throwing handler); the handler lives once, in the SDK library.
using AssertHandler = void (*)(const char* expression, const char* message, const char* file,
                               int line);

/// Installs `handler` (nullptr restores the default) and returns the previous one. Not thread-safe:
/// call during set-up.
CHOREO_SDK_API AssertHandler SetAssertHandler(AssertHandler handler);

/// Invokes the current handler. Used by CHOREO_ASSERT; not normally called directly.
CHOREO_SDK_API void AssertFailed(const char* expression, const char* message, const char* file, int line);

}  // namespace choreo::sdk

#if defined(CHOREO_ENABLE_ASSERTS)
#define CHOREO_ASSERT(cond, msg)                                            \
  do {                                                                      \
    if (!(cond)) ::choreo::sdk::AssertFailed(#cond, msg, __FILE__, __LINE__); \
  } while (false)
#else
#define CHOREO_ASSERT(cond, msg) \
  do {                           \
  } while (false)
#endif
