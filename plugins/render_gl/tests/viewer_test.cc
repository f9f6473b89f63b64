// The viewer object: it is an InteractiveViewer through Object::As, creating it touches no display,
// Render works offscreen (or refuses cleanly, naming the ray tracer), Run without a display fails
// with a reason instead of crashing, and screenshots are PNGs that read back pixel for pixel.
#include "viewer.h"

#include <png.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "png_file.h"

namespace choreo::render_gl {
namespace {

// a session that must never be reached: Run fails before it opens a window
class UnreachableSession final : public sdk::ViewerSession {
 public:
  double Time() const override { return 0.0; }
  double TimeStep() const override { return 0.01; }
  sdk::Status Step(int) override { return Touched(); }
  int FrameCount() const override { return 1; }
  int CurrentFrame() const override { return 0; }
  sdk::Status SeekFrame(int) override { return Touched(); }
  void BuildDrawList(sdk::DrawList&) override { touched = true; }
  sdk::Camera SceneCamera() override {
    touched = true;
    return {};
  }
  std::vector<sdk::ViewedObject> Objects() override {
    touched = true;
    return {};
  }
  sdk::Result<sdk::Value> GetParam(const std::string&, const std::string&) override {
    return Touched();
  }
  sdk::Status SetParam(const std::string&, const std::string&, const sdk::Value&) override {
    return Touched();
  }
  sdk::Result<std::vector<double>> ReadProbe(const std::string&, const std::string&) override {
    return Touched();
  }
  bool Pick(const sdk::PickEvent&) override {
    touched = true;
    return false;
  }
  std::string StatusLine() const override { return ""; }
  bool touched = false;

 private:
  sdk::Status Touched() {
    touched = true;
    return sdk::Status::Error("touched");
  }
};

// keeps an environment variable unset for one test and restores it afterwards
class ScopedUnset {
 public:
  explicit ScopedUnset(const char* name) : name_(name) {
    if (const char* v = std::getenv(name)) {
      saved_ = v;
      had_ = true;
    }
    unsetenv(name);
  }
  ~ScopedUnset() {
    if (had_) setenv(name_, saved_.c_str(), 1);
  }

 private:
  const char* name_;
  std::string saved_;
  bool had_ = false;
};

TEST(Viewer, IsAnInteractiveViewerThroughAs) {
  Viewer viewer{ViewerSettings{}};
  sdk::Object* object = &viewer;
  sdk::InteractiveViewer* interactive = object->As<sdk::InteractiveViewer>();
  ASSERT_NE(interactive, nullptr);
  EXPECT_EQ(interactive, static_cast<sdk::InteractiveViewer*>(&viewer));
  EXPECT_EQ(object->As<sdk::PickTarget>(), nullptr);
}

TEST(Viewer, RefusesAZeroSun) {
  ViewerSettings s;
  s.style.sun = {0, 0, 0};
  try {
    Viewer viewer(s);
    FAIL() << "a zero sun was accepted";
  } catch (const sdk::Error& e) {
    EXPECT_NE(std::string(e.what()).find("parameter 'sun'"), std::string::npos) << e.what();
  }
}

TEST(Viewer, RendersOffscreenWithoutADisplayOrSaysWhy) {
  ScopedUnset display("DISPLAY"), wayland("WAYLAND_DISPLAY");
  Viewer viewer{ViewerSettings{}};
  sdk::DrawList d;
  d.Sphere({0, 0, 0.5}, 0.5, {1, 0, 0, 1});
  d.Plane({0, 0, 0}, {0, 0, 1}, 10, {0.5, 0.5, 0.5, 1});
  sdk::Image im;
  im.width = 64;
  im.height = 48;
  sdk::Status ok = viewer.Render(d, sdk::Camera{}, im);
  if (!ok.ok()) {
    EXPECT_NE(ok.message().find("choreo.render_embree.tracer"), std::string::npos) << ok.message();
    GTEST_SKIP() << ok.message();
  }
  EXPECT_EQ(im.rgba.size(), 64u * 48u * 4u);
  EXPECT_FALSE(viewer.offscreen_description().empty());
  // a second frame reuses the context, at another size
  im.width = 32;
  im.height = 32;
  ASSERT_TRUE(viewer.Render(d, sdk::Camera{}, im).ok());
  EXPECT_EQ(im.rgba.size(), 32u * 32u * 4u);
}

TEST(Viewer, RejectsAbsurdImageSizes) {
  Viewer viewer{ViewerSettings{}};
  sdk::Image im;
  im.width = 0;
  im.height = 10;
  sdk::Status ok = viewer.Render(sdk::DrawList{}, sdk::Camera{}, im);
  ASSERT_FALSE(ok.ok());
  EXPECT_NE(ok.message().find("out of range"), std::string::npos) << ok.message();
}

TEST(Viewer, RunWithoutADisplayFailsWithAReason) {
  ScopedUnset display("DISPLAY"), wayland("WAYLAND_DISPLAY");
  Viewer viewer{ViewerSettings{}};
  UnreachableSession session;
  sdk::Status ok = viewer.Run(session, sdk::ViewerOptions{});
  ASSERT_FALSE(ok.ok());
  EXPECT_NE(ok.message().find("cannot open a window"), std::string::npos) << ok.message();
  EXPECT_FALSE(session.touched);
}

TEST(PngFile, WritesWhatReadsBack) {
  sdk::Image im;
  im.width = 5;
  im.height = 3;
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 5; ++x) {
      im.rgba.insert(im.rgba.end(), {uint8_t(40 * x), uint8_t(80 * y), uint8_t(7), uint8_t(255)});
    }
  }
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("render_gl_png_" + std::to_string(getpid()) + ".png"))
                               .string();
  ASSERT_TRUE(WritePng(path, im).ok());
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&png, path.c_str())) << png.message;
  EXPECT_EQ(png.width, 5u);
  EXPECT_EQ(png.height, 3u);
  EXPECT_EQ(png.format, static_cast<png_uint_32>(PNG_FORMAT_RGB));
  png.format = PNG_FORMAT_RGBA;
  std::vector<uint8_t> back(PNG_IMAGE_SIZE(png));
  ASSERT_TRUE(png_image_finish_read(&png, nullptr, back.data(), 0, nullptr)) << png.message;
  EXPECT_EQ(back, im.rgba);
  std::filesystem::remove(path);
}

TEST(PngFile, NamesAnUnwritablePath) {
  sdk::Image im;
  im.width = 1;
  im.height = 1;
  im.rgba = {1, 2, 3, 255};
  sdk::Status ok = WritePng("/nonexistent-dir/shot.png", im);
  ASSERT_FALSE(ok.ok());
  EXPECT_NE(ok.message().find("cannot write '/nonexistent-dir/shot.png'"), std::string::npos)
      << ok.message();
}

}  // namespace
}  // namespace choreo::render_gl
