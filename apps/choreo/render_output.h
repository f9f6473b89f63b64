// `choreo run --render`: frames of a run drawn by a renderer plugin into PNG files or a video
// (through an ffmpeg pipe), at a fixed simulated-time rate, with a camera framed from the scene.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "choreo/core/detached.h"
#include "choreo/core/world.h"
#include "choreo/sdk/renderer.h"

namespace choreo::app {

struct RenderOptions {
  std::string path;          ///< out.mp4 (.mkv, .webm, .mov), out.png (the last frame), or a folder/
  std::string still;         ///< optional: also write the last frame here (PNG)
  int width = 960;
  int height = 540;
  double fps = 30.0;          ///< video frames per second of playback
  double speed = 1.0;        ///< simulated seconds per second of playback
  int samples = 4;           ///< anti-aliasing samples per pixel
  std::string renderer = "choreo.render_embree.tracer";
};

/// Parses "WxH" (each side 16 to 8192); the error says what is wrong.
sdk::Status ParseSize(const std::string& text, int& width, int& height);

/// The camera a scene is seen from at first: the scene's World.camera() choices, else a view from
/// above and to the side that fits the draw list's bounded primitives (or, in a large field, the
/// first simulator with room around it).
sdk::Camera FrameCamera(core::World& world, const sdk::DrawList& draw);

/// Writes an RGBA image as PNG; the error names the path.
sdk::Status WritePng(const std::string& path, const sdk::Image& image);

/// The output side of a rendered run. Create() checks everything that can be checked before the
/// run starts (extension, ffmpeg, writable path, renderer plugin) so a bad option fails fast.
class RenderOutput {
 public:
  static sdk::Result<std::unique_ptr<RenderOutput>> Create(const RenderOptions& options);
  ~RenderOutput();

  /// Installs the frame callback on `world`.
  void Attach(core::World& world);
  /// Closes the video and writes the still; the error names what failed. Idempotent.
  sdk::Status Finish();
  int frames() const { return frames_; }
  const RenderOptions& options() const { return options_; }

 private:
  enum class Kind { kVideo, kFrames, kStill };
  RenderOutput() = default;
  sdk::Status Frame(core::World& world);
  sdk::Status Draw(core::World& world);
  sdk::Camera CameraFor(core::World& world, const sdk::DrawList& draw);

  RenderOptions options_;
  Kind kind_ = Kind::kVideo;
  std::unique_ptr<core::DetachedObject> renderer_;
  FILE* pipe_ = nullptr;
  sdk::Image last_;
  double last_time_ = -1.0;      // simulated time of last_
  core::World* world_ = nullptr;  // the attached world, for the final still
  int frames_ = 0;
  bool framed_ = false;
  glm::dvec3 offset_{0.0};  // eye − target, kept while following
  sdk::Camera camera_;
  bool finished_ = false;
};

}  // namespace choreo::app
