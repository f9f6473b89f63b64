// Symbol visibility of the SDK library (everything else builds with hidden visibility).
#pragma once

#if defined(_WIN32)
#define CHOREO_SDK_API
#else
/// Marks a class or function exported by libchoreo_sdk.so, so its vtable and type information
/// exist once for host and plugins.
#define CHOREO_SDK_API __attribute__((visibility("default")))
#endif
