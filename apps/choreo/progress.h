// The terminal progress line of `choreo run`: the kernel reports progress through
// World::RunUntil's callback, and the app decides how it looks.
#pragma once

#include "choreo/core/world.h"

namespace choreo::app {

/// A callback that rewrites one line on stderr (simulated time, steps/s, time left) about four
/// times a second, or an empty function when stderr is not a terminal (piped runs stay quiet).
core::ProgressFn TerminalProgress();

}  // namespace choreo::app
