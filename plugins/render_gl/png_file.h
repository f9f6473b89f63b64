// Screenshots: an 8-bit RGBA image written as an RGB PNG through libpng.
#pragma once

#include <string>

#include "choreo/sdk/renderer.h"
#include "choreo/sdk/status.h"

namespace choreo::render_gl {

/// Writes `image` (row 0 at the top) to `path` as an 8-bit RGB PNG; alpha is dropped, since a
/// window's alpha channel carries no meaning. The error names the path and the reason.
sdk::Status WritePng(const std::string& path, const sdk::Image& image);

}  // namespace choreo::render_gl
