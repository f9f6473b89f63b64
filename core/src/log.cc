// The kernel's log sink.
#include "choreo/core/log.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>

namespace choreo::core {

namespace {

std::mutex g_mutex;
LogSink g_sink;

const char* LevelName(sdk::LogLevel level) {
  switch (level) {
    case sdk::LogLevel::kDebug: return "debug";
    case sdk::LogLevel::kInfo: return "info";
    case sdk::LogLevel::kWarning: return "warning";
    case sdk::LogLevel::kError: return "error";
  }
  return "log";
}

}  // namespace

sdk::LogLevel DefaultLogThreshold() {
  static const sdk::LogLevel threshold = [] {
    const char* env = std::getenv("CHOREO_LOG");
    if (env && std::strcmp(env, "debug") == 0) return sdk::LogLevel::kDebug;
    if (env && std::strcmp(env, "info") == 0) return sdk::LogLevel::kInfo;
    if (env && std::strcmp(env, "error") == 0) return sdk::LogLevel::kError;
    return sdk::LogLevel::kWarning;
  }();
  return threshold;
}

LogSink SetLogSink(LogSink sink) {
  std::lock_guard<std::mutex> lock(g_mutex);
  LogSink previous = std::move(g_sink);
  g_sink = std::move(sink);
  return previous;
}

void Log(sdk::LogLevel level, std::string_view line) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_sink) {
    g_sink(level, line);
    return;
  }
  if (level < DefaultLogThreshold()) return;
  std::fprintf(stderr, "choreo %s: %.*s\n", LevelName(level), static_cast<int>(line.size()),
               line.data());
}

}  // namespace choreo::core
