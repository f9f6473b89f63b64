// The kernel's log: one sink for the host app, the Python module and plugin objects.
#pragma once

#include <functional>
#include <string_view>

#include "choreo/sdk/host.h"

namespace choreo::core {

/// Where log lines go. The default writes warnings and errors to stderr, and everything when the
/// environment variable CHOREO_LOG is "debug" or "info" at first use.
using LogSink = std::function<void(sdk::LogLevel level, std::string_view line)>;

/// Replaces the sink (nullptr restores the default) and returns the previous one.
LogSink SetLogSink(LogSink sink);
/// Writes one line.
void Log(sdk::LogLevel level, std::string_view line);
/// The lowest level the default sink prints.
sdk::LogLevel DefaultLogThreshold();

}  // namespace choreo::core
