// A headless OpenGL 3.3 core context through EGL, with a framebuffer to draw into and read back:
// what Renderer::Render uses, so the viewer renders frames without a display (Mesa's llvmpipe on
// a build machine, or a GPU's EGL device).
#pragma once

#include <memory>
#include <string>

#include "choreo/sdk/renderer.h"
#include "choreo/sdk/status.h"

namespace choreo::render_gl {

class OffscreenContext {
 public:
  /// Creates the context and makes it current. Tries Mesa's surfaceless platform, then each EGL
  /// device, then the default display; the error lists why each one failed.
  static sdk::Result<std::unique_ptr<OffscreenContext>> Create();
  /// Releases the framebuffer and the context (which must not be current on another thread).
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  /// Makes the context current on the calling thread.
  sdk::Status MakeCurrent();
  /// Binds a `width` × `height` framebuffer with `samples` samples per pixel (0 or 1: none),
  /// making a new one when the size or the samples change. The context must be current.
  sdk::Status BindTarget(int width, int height, int samples);
  /// Resolves the bound target and reads it into `out` (resized; RGBA, row 0 at the top).
  void ReadTarget(sdk::Image& out);
  /// Which platform and renderer the context runs on, e.g. "EGL surfaceless, llvmpipe (...)".
  const std::string& description() const { return description_; }

 private:
  OffscreenContext() = default;
  void FreeTarget();

  void* display_ = nullptr;  // EGLDisplay, kept out of this header (EGL pulls in platform types)
  void* context_ = nullptr;  // EGLContext
  void* surface_ = nullptr;  // EGLSurface: a 1x1 pbuffer where surfaceless contexts are refused
  std::string description_;
  unsigned draw_fbo_ = 0, resolve_fbo_ = 0;
  unsigned color_ = 0, depth_ = 0, resolve_color_ = 0;
  int width_ = 0, height_ = 0, samples_ = -1;
};

/// Reads the currently bound read framebuffer's `width` × `height` pixels into `out` (RGBA, row 0
/// at the top, alpha forced to 255). The context must be current.
void ReadPixels(int width, int height, sdk::Image& out);

}  // namespace choreo::render_gl
