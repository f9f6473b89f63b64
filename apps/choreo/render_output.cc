// Rendered runs: PNG frames, videos through ffmpeg, stills.
#include "render_output.h"

#include <png.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include <glm/geometric.hpp>

#include "choreo/core/plugin_registry.h"

namespace choreo::app {

namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string Extension(const std::string& path) {
  const size_t slash = path.rfind('/');
  const size_t dot = path.rfind('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return Lower(path.substr(dot));
}

bool IsDirectory(const std::string& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// mkdir -p
sdk::Status MakeDirectories(const std::string& dir) {
  std::string path;
  std::stringstream in(dir);
  std::string part;
  if (!dir.empty() && dir[0] == '/') path = "/";
  while (std::getline(in, part, '/')) {
    if (part.empty()) continue;
    path += part + "/";
    if (mkdir(path.c_str(), 0755) != 0 && errno != EEXIST) {
      return sdk::Status::Error("cannot create folder '" + path + "': " + std::strerror(errno));
    }
  }
  return sdk::Status::Ok();
}

std::string Parent(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
}

sdk::Status CheckWritableFile(const std::string& path) {
  const std::string dir = Parent(path);
  if (!IsDirectory(dir)) {
    return sdk::Status::Error("cannot write '" + path + "': folder '" + dir + "' does not exist");
  }
  if (access(dir.c_str(), W_OK) != 0) {
    return sdk::Status::Error("cannot write '" + path + "': " + std::strerror(errno));
  }
  return sdk::Status::Ok();
}

bool OnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream in(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(in, dir, ':')) {
    if (!dir.empty() && access((dir + "/" + program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

sdk::Status ParseSize(const std::string& text, int& width, int& height) {
  const size_t x = text.find_first_of("xX");
  char* end = nullptr;
  long w = x == std::string::npos ? 0 : std::strtol(text.c_str(), &end, 10);
  bool ok = x != std::string::npos && end == text.c_str() + x;
  long h = ok ? std::strtol(text.c_str() + x + 1, &end, 10) : 0;
  ok = ok && *end == '\0';
  if (!ok) return sdk::Status::Error("--size '" + text + "' is not WIDTHxHEIGHT, for example 1280x720");
  if (w < 16 || h < 16 || w > 8192 || h > 8192) {
    return sdk::Status::Error("--size " + text + " is out of range: each side must be 16 to 8192 pixels");
  }
  width = static_cast<int>(w);
  height = static_cast<int>(h);
  return sdk::Status::Ok();
}

sdk::Status WritePng(const std::string& path, const sdk::Image& image) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return sdk::Status::Error("cannot write '" + path + "': " + std::strerror(errno));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    return sdk::Status::Error("cannot write '" + path + "': PNG encoding failed");
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, const_cast<png_bytep>(&image.rgba[static_cast<size_t>(y) * image.width * 4]));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(f) != 0) return sdk::Status::Error("cannot write '" + path + "': " + std::strerror(errno));
  return sdk::Status::Ok();
}

sdk::Result<std::unique_ptr<RenderOutput>> RenderOutput::Create(const RenderOptions& options) {
  std::unique_ptr<RenderOutput> out(new RenderOutput());
  out->options_ = options;
  const std::string& path = options.path;
  const std::string ext = Extension(path);
  if (!path.empty() && (path.back() == '/' || IsDirectory(path))) {
    out->kind_ = Kind::kFrames;
    sdk::Status ok = MakeDirectories(path);
    if (!ok.ok()) return ok;
    if (access(path.c_str(), W_OK) != 0) {
      return sdk::Status::Error("cannot write frames into '" + path + "': " + std::strerror(errno));
    }
  } else if (ext == ".png") {
    out->kind_ = Kind::kStill;
  } else if (ext == ".mp4" || ext == ".mkv" || ext == ".webm" || ext == ".mov") {
    out->kind_ = Kind::kVideo;
    if (!OnPath("ffmpeg")) {
      return sdk::Status::Error("--render " + path + " needs ffmpeg, which is not installed (apt-get install "
                                "ffmpeg); or write PNG frames instead: --render out/frames/");
    }
  } else {
    return sdk::Status::Error("--render '" + path + "': unknown output type '" + (ext.empty() ? "(none)" : ext) +
                              "'; use a video (.mp4, .mkv, .webm, .mov), a still (.png), or a folder for "
                              "PNG frames (ending in '/')");
  }
  if (out->kind_ != Kind::kFrames) {
    sdk::Status ok = CheckWritableFile(path);
    if (!ok.ok()) return ok;
  }
  if (!options.still.empty()) {
    if (Extension(options.still) != ".png") {
      return sdk::Status::Error("--still '" + options.still + "' must be a .png file");
    }
    sdk::Status ok = CheckWritableFile(options.still);
    if (!ok.ok()) return ok;
  }
  if (!(options.fps > 0.0 && options.fps <= 1000.0)) {
    return sdk::Status::Error("--fps " + std::to_string(options.fps) + " is out of range (0, 1000]");
  }
  if (!(options.speed > 0.0 && options.speed <= 1e6)) {
    return sdk::Status::Error("--speed " + std::to_string(options.speed) + " is out of range (0, 1e6]");
  }
  auto factory = core::PluginRegistry::Global().Find(options.renderer);
  if (!factory.ok()) {
    return sdk::Status::Error("--render needs the renderer '" + options.renderer + "': " +
                              factory.status().message());
  }
  auto made = core::DetachedObject::Create(*factory.value(), {{"samples", int64_t{options.samples}}}, "renderer");
  if (!made.ok()) return made.status();
  out->renderer_ = std::move(made).value();
  if (out->kind_ == Kind::kVideo) {
    // a dead ffmpeg must show up as a failed write, not kill the host
    signal(SIGPIPE, SIG_IGN);
    std::ostringstream cmd;
    cmd << "ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgba -s " << options.width << "x" << options.height
        << " -r " << options.fps << " -i - -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p"
        << " -crf 20 " << Quote(path);
    out->pipe_ = popen(cmd.str().c_str(), "w");
    if (!out->pipe_) return sdk::Status::Error("cannot start ffmpeg: " + std::string(std::strerror(errno)));
  }
  return out;
}

RenderOutput::~RenderOutput() { (void)Finish(); }

void RenderOutput::Attach(core::World& world) {
  world_ = &world;
  // one frame per speed/fps simulated seconds, so the video plays `speed` times real time
  world.SetFrameCallback(options_.speed / options_.fps, [this](core::World& w) { return Frame(w); });
}

sdk::Camera FrameCamera(core::World& world, const sdk::DrawList& draw) {
  // frame every bounded primitive from above and to the side
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const sdk::Primitive& p : draw.primitives) {
    if (p.type == sdk::PrimitiveType::kPlane || p.type == sdk::PrimitiveType::kLabel) continue;
    const double r = std::max({p.radius, p.size.x, p.size.y, p.size.z});
    for (const glm::dvec3& q : {p.a, p.type == sdk::PrimitiveType::kSphere || p.type == sdk::PrimitiveType::kBox ? p.a : p.b}) {
      lo = glm::min(lo, q - glm::dvec3(r));
      hi = glm::max(hi, q + glm::dvec3(r));
    }
    for (const glm::dvec3& v : p.vertices) {
      lo = glm::min(lo, v);
      hi = glm::max(hi, v);
    }
  }
  if (lo.x > hi.x) lo = hi = glm::dvec3(0.0);
  // a creature in a large field: frame the first simulator, with room around it
  const std::vector<core::ObjectInfo> objects = world.Objects();
  for (uint32_t i = 0; i < objects.size(); ++i) {
    if (objects[i].kind != CHOREO_KIND_SIMULATOR) continue;
    auto pts = world.ReadProbe(i, "positions");
    if (!pts.ok() || pts.value().data.empty()) break;
    glm::dvec3 slo(1e300), shi(-1e300);
    for (size_t k = 0; k + 2 < pts.value().data.size(); k += 3) {
      const glm::dvec3 p(pts.value().data[k], pts.value().data[k + 1], pts.value().data[k + 2]);
      slo = glm::min(slo, p);
      shi = glm::max(shi, p);
    }
    const glm::dvec3 margin(0.4 * glm::length(shi - slo));
    lo = glm::max(lo, slo - margin);
    hi = glm::min(hi, shi + margin);
    break;
  }
  const core::World::View& view = world.view();
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double radius = std::max(0.5, 0.5 * glm::length(hi - lo));
  sdk::Camera camera;
  camera.vertical_fov = view.vertical_fov;
  camera.target = view.target.value_or(centre);
  const double distance = 1.05 * radius / std::sin(0.5 * camera.vertical_fov);
  camera.eye = view.eye.value_or(camera.target + distance * glm::normalize(glm::dvec3(0.55, -1.0, 0.6)));
  return camera;
}

sdk::Camera RenderOutput::CameraFor(core::World& world, const sdk::DrawList& draw) {
  const core::World::View& view = world.view();
  if (!framed_) {
    camera_ = FrameCamera(world, draw);
    offset_ = camera_.eye - camera_.target;
    framed_ = true;
  }
  if (!view.follow.empty()) {
    auto index = world.Find(view.follow);
    if (index.ok()) {
      auto com = world.ReadProbe(index.value(), "center_of_mass");
      if (com.ok()) {
        camera_.target = {com.value().data[0], com.value().data[1], com.value().data[2]};
        camera_.eye = camera_.target + offset_;
      }
    }
  }
  return camera_;
}

sdk::Status RenderOutput::Draw(core::World& world) {
  sdk::DrawList draw;
  world.BuildDrawList(draw);
  const sdk::Camera camera = CameraFor(world, draw);
  last_.width = options_.width;
  last_.height = options_.height;
  sdk::Status ok = renderer_->as<sdk::Renderer>()->Render(draw, camera, last_);
  if (!ok.ok()) return sdk::Status::Error("renderer '" + options_.renderer + "': " + ok.message());
  last_time_ = world.time();
  return ok;
}

sdk::Status RenderOutput::Frame(core::World& world) {
  // a still shows only the end of the run, drawn in Finish
  if (kind_ == Kind::kStill) {
    ++frames_;
    return sdk::Status::Ok();
  }
  sdk::Status ok = Draw(world);
  if (!ok.ok()) return ok;
  if (kind_ == Kind::kVideo) {
    const size_t bytes = last_.rgba.size();
    if (std::fwrite(last_.rgba.data(), 1, bytes, pipe_) != bytes) {
      return sdk::Status::Error("writing to ffmpeg for '" + options_.path + "' failed (ffmpeg stopped?)");
    }
  } else if (kind_ == Kind::kFrames) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05d.png", frames_);
    std::string dir = options_.path;
    if (dir.back() != '/') dir += '/';
    ok = WritePng(dir + name, last_);
    if (!ok.ok()) return ok;
  }
  ++frames_;
  return sdk::Status::Ok();
}

sdk::Status RenderOutput::Finish() {
  if (finished_) return sdk::Status::Ok();
  finished_ = true;
  sdk::Status result = sdk::Status::Ok();
  if (pipe_) {
    const int status = pclose(pipe_);
    pipe_ = nullptr;
    if (status != 0) {
      result = sdk::Status::Error("ffmpeg failed writing '" + options_.path + "' (exit status " +
                                  std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
    }
  }
  // a still shows the end of the run, even between two video frames
  const bool want_still = kind_ == Kind::kStill || !options_.still.empty();
  if (want_still && frames_ > 0 && world_ && world_->frame_error().ok() && world_->time() > last_time_) {
    sdk::Status ok = Draw(*world_);
    if (!ok.ok() && result.ok()) result = ok;
  }
  if (frames_ > 0) {
    if (kind_ == Kind::kStill) {
      sdk::Status ok = WritePng(options_.path, last_);
      if (!ok.ok() && result.ok()) result = ok;
    }
    if (!options_.still.empty()) {
      sdk::Status ok = WritePng(options_.still, last_);
      if (!ok.ok() && result.ok()) result = ok;
    }
  }
  return result;
}

}  // namespace choreo::app
