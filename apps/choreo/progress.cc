// choreo run's progress line (see progress.h).
#include "progress.h"

#include <unistd.h>

#include <cstdio>

namespace choreo::app {

core::ProgressFn TerminalProgress() {
  if (!isatty(STDERR_FILENO)) return {};
  return [](const core::Progress& p) {
    const double done = p.time - p.start_time;
    const double total = p.until - p.start_time;
    const double rate = p.wall_seconds > 0 ? p.steps / p.wall_seconds : 0.0;
    const double eta = done > 0 ? p.wall_seconds * (total - done) / done : 0.0;
    std::fprintf(stderr, "\r  t = %.3f / %.3f s   %.0f steps/s   ETA %.1f s   ", p.time, p.until,
                 rate, p.finished ? 0.0 : eta);
    if (p.finished) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
}

}  // namespace choreo::app
