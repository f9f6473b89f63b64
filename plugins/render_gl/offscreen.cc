// Headless OpenGL through EGL (see offscreen.h).
#include "offscreen.h"

// EGL's platform header would otherwise include Xlib, whose macros (Status, None, Bool) collide
// with ordinary C++ names
#define EGL_NO_X11 1
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <vector>

#include "gl_api.h"

namespace choreo::render_gl {

namespace {

std::string Hex(EGLint code) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%04x", static_cast<unsigned>(code));
  return buf;
}

bool HasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

// one display to try, with the name used in messages
struct Candidate {
  EGLDisplay display;
  std::string name;
};

std::vector<Candidate> Candidates(std::string& problems) {
  std::vector<Candidate> out;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  // Mesa's surfaceless platform needs neither a display server nor a GPU
  if (get_platform_display && HasExtension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay d =
        get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY) out.push_back({d, "EGL surfaceless"});
  }
  // a GPU driver's headless devices
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (get_platform_display && query_devices && HasExtension(client, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[8];
    EGLint count = 0;
    if (query_devices(8, devices, &count)) {
      for (EGLint k = 0; k < count; ++k) {
        EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[k], nullptr);
        if (d != EGL_NO_DISPLAY) out.push_back({d, "EGL device " + std::to_string(k)});
      }
    }
  }
  EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (d != EGL_NO_DISPLAY) out.push_back({d, "EGL default display"});
  if (out.empty()) problems += "\n  no EGL display is available (error " + Hex(eglGetError()) + ")";
  return out;
}

}  // namespace

sdk::Result<std::unique_ptr<OffscreenContext>> OffscreenContext::Create() {
  std::string problems;
  for (const Candidate& c : Candidates(problems)) {
    EGLint major = 0, minor = 0;
    if (!eglInitialize(c.display, &major, &minor)) {
      problems += "\n  " + c.name + ": eglInitialize failed (" + Hex(eglGetError()) + ")";
      continue;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      problems += "\n  " + c.name + ": no desktop OpenGL (" + Hex(eglGetError()) + ")";
      continue;
    }
    // a pbuffer-capable config where there is one; otherwise a config-less context
    // clang-format off: attribute lists read as key, value pairs
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                     EGL_PBUFFER_BIT,
                                     EGL_RENDERABLE_TYPE,
                                     EGL_OPENGL_BIT,
                                     EGL_RED_SIZE,
                                     8,
                                     EGL_GREEN_SIZE,
                                     8,
                                     EGL_BLUE_SIZE,
                                     8,
                                     EGL_NONE};
    // clang-format on
    EGLConfig config = nullptr;
    EGLint configs = 0;
    if (!eglChooseConfig(c.display, config_attribs, &config, 1, &configs) || configs < 1) {
      config = nullptr;
    }
    // clang-format off
    const EGLint context_attribs[] = {
        EGL_CONTEXT_MAJOR_VERSION, 3,
        EGL_CONTEXT_MINOR_VERSION, 3,
        EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
        EGL_NONE};
    // clang-format on
    EGLContext context = eglCreateContext(c.display, config, EGL_NO_CONTEXT, context_attribs);
    if (context == EGL_NO_CONTEXT) {
      problems += "\n  " + c.name + ": no OpenGL 3.3 core context (" + Hex(eglGetError()) + ")";
      continue;
    }
    // surfaceless where allowed, else a tiny pbuffer: the frames go to a framebuffer object
    EGLSurface surface = EGL_NO_SURFACE;
    if (!eglMakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) && config) {
      const EGLint pbuffer_attribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
      surface = eglCreatePbufferSurface(c.display, config, pbuffer_attribs);
      if (surface == EGL_NO_SURFACE || !eglMakeCurrent(c.display, surface, surface, context)) {
        if (surface != EGL_NO_SURFACE) eglDestroySurface(c.display, surface);
        surface = EGL_NO_SURFACE;
      }
    }
    if (eglGetCurrentContext() != context) {
      problems +=
          "\n  " + c.name + ": the context cannot be made current (" + Hex(eglGetError()) + ")";
      eglDestroyContext(c.display, context);
      continue;
    }
    std::unique_ptr<OffscreenContext> out(new OffscreenContext());
    out->display_ = c.display;
    out->context_ = context;
    out->surface_ = surface;
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    out->description_ = c.name + ", " + (renderer ? renderer : "unknown renderer");
    return out;
  }
  return sdk::Status::Error("no offscreen OpenGL 3.3 context:" + problems);
}

OffscreenContext::~OffscreenContext() {
  // the display stays initialised: other contexts of this process may share it
  if (MakeCurrent().ok()) FreeTarget();
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (surface_) eglDestroySurface(display_, surface_);
  eglDestroyContext(display_, context_);
  eglReleaseThread();
}

sdk::Status OffscreenContext::MakeCurrent() {
  if (eglGetCurrentContext() == context_) return sdk::Status::Ok();
  if (!eglMakeCurrent(display_, surface_, surface_, context_)) {
    return sdk::Status::Error("the offscreen OpenGL context cannot be made current (" +
                              Hex(eglGetError()) + ")");
  }
  return sdk::Status::Ok();
}

void OffscreenContext::FreeTarget() {
  glDeleteFramebuffers(1, &draw_fbo_);
  glDeleteFramebuffers(1, &resolve_fbo_);
  glDeleteRenderbuffers(1, &color_);
  glDeleteRenderbuffers(1, &depth_);
  glDeleteRenderbuffers(1, &resolve_color_);
  draw_fbo_ = resolve_fbo_ = color_ = depth_ = resolve_color_ = 0;
  width_ = height_ = 0;
  samples_ = -1;
}

sdk::Status OffscreenContext::BindTarget(int width, int height, int samples) {
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples = samples > 1 ? std::min(samples, static_cast<int>(max_samples)) : 0;
  if (width != width_ || height != height_ || samples != samples_) {
    FreeTarget();
    // the drawn buffers (multisampled when asked), then a plain one to resolve into
    glGenFramebuffers(1, &draw_fbo_);
    glGenRenderbuffers(1, &color_);
    glGenRenderbuffers(1, &depth_);
    glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
    glBindRenderbuffer(GL_RENDERBUFFER, color_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    GLenum complete = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (samples > 0 && complete == GL_FRAMEBUFFER_COMPLETE) {
      glGenFramebuffers(1, &resolve_fbo_);
      glGenRenderbuffers(1, &resolve_color_);
      glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
      glBindRenderbuffer(GL_RENDERBUFFER, resolve_color_);
      glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                resolve_color_);
      complete = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    }
    if (complete != GL_FRAMEBUFFER_COMPLETE) {
      FreeTarget();
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      return sdk::Status::Error("render_gl: a " + std::to_string(width) + "x" +
                                std::to_string(height) + " framebuffer with " +
                                std::to_string(samples) + " samples is incomplete (status " +
                                std::to_string(complete) + ")");
    }
    width_ = width;
    height_ = height;
    samples_ = samples;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
  return sdk::Status::Ok();
}

void OffscreenContext::ReadTarget(sdk::Image& out) {
  if (resolve_fbo_) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
  } else {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo_);
  }
  ReadPixels(width_, height_, out);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void ReadPixels(int width, int height, sdk::Image& out) {
  out.width = width;
  out.height = height;
  const size_t row = static_cast<size_t>(width) * 4;
  std::vector<uint8_t> bottom_up(row * height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  // OpenGL's row 0 is the bottom one
  out.rgba.resize(row * height);
  for (int y = 0; y < height; ++y) {
    std::memcpy(&out.rgba[row * y], &bottom_up[row * (height - 1 - y)], row);
  }
  for (size_t k = 3; k < out.rgba.size(); k += 4) out.rgba[k] = 255;
}

}  // namespace choreo::render_gl
