// The OpenGL viewer: a RENDERER that draws DrawLists with OpenGL 3.3 core and, through the
// InteractiveViewer ability, runs `choreo view`'s window: GLFW for the window and input, Dear ImGui
// for the playback, timeline and per-object panels. Render() works without a display through an
// EGL offscreen context; nothing touches a display until Run() or Render() is called, so creating
// the object never needs one.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "choreo/sdk/renderer.h"
#include "choreo/sdk/settings.h"
#include "choreo/sdk/viewer.h"
#include "gl_scene.h"

namespace choreo::render_gl {

class OffscreenContext;

/// The factory's parameters (Fields() names, bounds and docs; defaults are the initialisers).
struct ViewerSettings {
  int msaa = 4;              ///< samples per pixel; 0 or 1 turns multisampling off
  bool vsync = true;         ///< wait for the display's refresh between frames
  SceneStyle style;          ///< background, sun, grid
  int steps_per_frame = 10;  ///< world steps per drawn frame while playing
  bool autoplay = true;      ///< start playing when the window opens

  /// The field table of the `viewer` factory.
  static sdk::FieldList<ViewerSettings> Fields();
};

class Viewer final : public sdk::Renderer, public sdk::InteractiveViewer {
 public:
  using Settings = ViewerSettings;
  Viewer(const ViewerSettings& settings, sdk::Host&) : Viewer(settings) {}
  /// Throws sdk::Error for a zero sun direction.
  explicit Viewer(const ViewerSettings& settings);
  ~Viewer() override;

  /// Draws one frame offscreen (EGL) and reads it back. Labels are not drawn (they belong to the
  /// window's overlay). Fails cleanly, naming the ray tracer as the alternative, where no
  /// offscreen OpenGL 3.3 context can be made.
  sdk::Status Render(const sdk::DrawList& draw, const sdk::Camera& camera,
                     sdk::Image& out) override;
  /// Opens the window and runs until it closes, Escape is pressed or `options.max_frames` frames
  /// are drawn. Fails, saying why, where GLFW finds no display or no OpenGL 3.3 core context.
  sdk::Status Run(sdk::ViewerSession& session, const sdk::ViewerOptions& options) override;

  const ViewerSettings& settings() const { return s_; }
  /// The offscreen context's platform and renderer after a successful Render, else "".
  std::string offscreen_description() const;

 protected:
  sdk::Ability* FindAbility(std::string_view id) override;

 private:
  ViewerSettings s_;
  std::unique_ptr<OffscreenContext> offscreen_;
  std::unique_ptr<GlScene> offscreen_scene_;
  std::string offscreen_error_;  // kept, so a machine without EGL is not probed every frame
};

}  // namespace choreo::render_gl
