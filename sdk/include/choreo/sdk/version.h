// Versions: the ABI version (plugin_abi.h), the SDK semver, and the build configuration.
#pragma once

#include "choreo/sdk/export.h"

namespace choreo::sdk {

/// The SDK's semantic version, "MAJOR.MINOR.PATCH".
CHOREO_SDK_API const char* SdkVersion();
/// The build configuration of the SDK library ("RelWithDebInfo, asserts on, gcc 12.2").
CHOREO_SDK_API const char* BuildConfiguration();
/// The build tag the SDK library was compiled with (compare with CHOREO_BUILD_TAG).
CHOREO_SDK_API unsigned long long SdkBuildTag();

}  // namespace choreo::sdk
