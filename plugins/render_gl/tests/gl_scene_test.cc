// The OpenGL drawing, checked offscreen (EGL) by what a frame must show: each primitive type lands
// where the camera puts it, capsules are a cylinder and two spheres, translucent things blend, bad
// data is skipped without a GL error. Skipped where the machine has no offscreen OpenGL 3.3.
#include "gl_scene.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "gl_api.h"
#include "offscreen.h"

namespace choreo::render_gl {
namespace {

struct Rgb {
  int r, g, b;
};

Rgb At(const sdk::Image& im, int x, int y) {
  const uint8_t* p = &im.rgba[(static_cast<size_t>(y) * im.width + x) * 4];
  return {p[0], p[1], p[2]};
}

int Difference(const Rgb& a, const Rgb& b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
}

class GlSceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto context = OffscreenContext::Create();
    if (!context.ok()) {
      GTEST_SKIP() << context.status().message();
    }
    context_ = std::move(context.value());
    SceneStyle style;
    style.background = {0.0, 0.0, 0.0};  // black: anything drawn stands out
    auto scene = GlScene::Create(style);
    ASSERT_TRUE(scene.ok()) << scene.status().message();
    scene_ = std::move(scene.value());
  }
  void TearDown() override {
    if (context_) {
      ASSERT_TRUE(context_->MakeCurrent().ok());
    }
    scene_.reset();
    context_.reset();
  }

  sdk::Image Draw(const sdk::DrawList& d, const sdk::Camera& cam, int w = 160, int h = 120,
                  int samples = 4) {
    sdk::Image im;
    EXPECT_TRUE(context_->BindTarget(w, h, samples).ok());
    scene_->Draw(d, cam, w, h);
    context_->ReadTarget(im);
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
    return im;
  }

  std::unique_ptr<OffscreenContext> context_;
  std::unique_ptr<GlScene> scene_;
};

// looking along +y at the origin, z up
const sdk::Camera kFront{{0, -6, 0}, {0, 0, 0}, {0, 0, 1}, 0.8};

TEST_F(GlSceneTest, TheBallIsWhereTheCameraLooks) {
  SceneStyle style;  // the default sky
  scene_->set_style(style);
  sdk::DrawList d;
  d.Plane({0, 0, 0}, {0, 0, 1}, 40, {0.6, 0.6, 0.6, 1});
  d.Sphere({0, 0, 1}, 1.0, {0.9, 0.1, 0.1, 1});
  const sdk::Camera cam{{0, -8, 3}, {0, 0, 1}, {0, 0, 1}, 0.8};
  const sdk::Image im = Draw(d, cam);
  ASSERT_EQ(im.width, 160);
  ASSERT_EQ(im.height, 120);
  ASSERT_EQ(im.rgba.size(), 160u * 120u * 4u);
  const Rgb centre = At(im, 80, 60);
  EXPECT_GT(centre.r, 2 * centre.g);
  EXPECT_GT(centre.r, 60);
  // the top corners see the sky (blue-ish), the bottom corners the grey ground
  const Rgb sky = At(im, 2, 2), ground = At(im, 2, 117);
  EXPECT_GT(sky.b, sky.r);
  EXPECT_LT(std::abs(ground.r - ground.b), 40);
  EXPECT_GT(Difference(centre, sky), 60);
  EXPECT_EQ(scene_->last_counts().spheres, 1);
  EXPECT_EQ(scene_->last_counts().planes, 1);
}

TEST_F(GlSceneTest, EveryPrimitiveTypeDrawsAtTheCentre) {
  const Rgb black{0, 0, 0};
  const sdk::Color white{1, 1, 1, 1};
  std::vector<std::pair<const char*, sdk::DrawList>> cases(7);
  cases[0].first = "sphere";
  cases[0].second.Sphere({0, 0, 0}, 0.5, white);
  cases[1].first = "capsule";
  cases[1].second.Capsule({-1, 0, 0}, {1, 0, 0}, 0.3, white);
  cases[2].first = "box";
  cases[2].second.Box({0, 0, 0}, {0.5, 0.5, 0.5}, glm::angleAxis(0.5, glm::dvec3(0, 0, 1)), white);
  cases[3].first = "cylinder";
  cases[3].second.Cylinder({0, 0, -1}, {0, 0, 1}, 0.4, white);
  cases[4].first = "line";
  cases[4].second.Line({-2, 0, 0}, {2, 0, 0}, 3.0, white);
  cases[5].first = "plane";
  cases[5].second.Plane({0, 0, 0}, {0, -1, 0}, 2.0, white);
  cases[6].first = "mesh";
  cases[6].second.Mesh({{-1, 0, -1}, {1, 0, -1}, {0, 0, 1}}, white);
  for (const auto& [name, d] : cases) {
    const sdk::Image im = Draw(d, kFront);
    EXPECT_GT(Difference(At(im, 80, 60), black), 60) << name;
    // a corner stays background
    EXPECT_EQ(Difference(At(im, 1, 1), black), 0) << name;
  }
}

TEST_F(GlSceneTest, CapsulesAreACylinderAndTwoSpheres) {
  sdk::DrawList d;
  d.Capsule({-1, 0, 0}, {1, 0, 0}, 0.2, {1, 1, 1, 1});
  const sdk::Image im = Draw(d, kFront);
  EXPECT_EQ(scene_->last_counts().cylinders, 1);
  EXPECT_EQ(scene_->last_counts().spheres, 2);
  // the rounded end reaches past the segment's end by the radius: x = 1.15 is covered
  const double half_w = std::tan(0.4) * 160.0 / 120.0;
  const int x_end = static_cast<int>(80 + 80 * (1.15 / 6.0) / half_w);
  EXPECT_GT(Difference(At(im, x_end, 60), Rgb{0, 0, 0}), 30);
}

TEST_F(GlSceneTest, SmallThingsOnScreenGetCoarserMeshes) {
  sdk::DrawList near_big, far_small;
  near_big.Sphere({0, 0, 0}, 1.5, {1, 1, 1, 1});  // about 35 px of radius
  far_small.Sphere({0, 0, 0}, 0.02, {1, 1, 1, 1});
  far_small.Cylinder({-0.01, 0, 0}, {0.01, 0, 0}, 0.02, {1, 1, 1, 1});
  Draw(near_big, kFront);
  EXPECT_EQ(scene_->last_counts().detail[0], 1);
  const sdk::Image im = Draw(far_small, kFront);
  EXPECT_EQ(scene_->last_counts().detail[2], 2);
  // coarse, but still there
  EXPECT_GT(Difference(At(im, 80, 60), Rgb{0, 0, 0}), 60);
}

TEST_F(GlSceneTest, LabelsAreLeftToTheOverlay) {
  sdk::DrawList d;
  d.Label({0, 0, 0}, "hello", {1, 1, 1, 1});
  const sdk::Image im = Draw(d, kFront);
  for (size_t k = 0; k < im.rgba.size(); k += 4) {
    ASSERT_EQ(im.rgba[k] + im.rgba[k + 1] + im.rgba[k + 2], 0);
  }
}

TEST_F(GlSceneTest, TranslucentThingsBlendOverOpaqueOnes) {
  sdk::DrawList d;
  d.Sphere({0, 0, 0}, 1.0, {1, 0, 0, 1});
  // a blue veil in front, drawn first: order must not matter
  sdk::DrawList veiled;
  veiled.Plane({0, -2, 0}, {0, -1, 0}, 4.0, {0, 0, 1, 0.5});
  veiled.Sphere({0, 0, 0}, 1.0, {1, 0, 0, 1});
  const Rgb plain = At(Draw(d, kFront), 80, 60);
  const Rgb mixed = At(Draw(veiled, kFront), 80, 60);
  EXPECT_GT(plain.r, 100);
  EXPECT_LT(plain.b, 20);
  // half the red ball shows through the half-opaque veil, tinted blue
  EXPECT_GT(mixed.r, 0.4 * plain.r) << plain.r;
  EXPECT_LT(mixed.r, 0.6 * plain.r) << plain.r;
  EXPECT_GT(mixed.b, 40);
}

TEST_F(GlSceneTest, BadDataIsSkippedWithoutAGlError) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  sdk::DrawList d;
  d.Sphere({nan, 0, 0}, 1.0, {1, 1, 1, 1});
  d.Sphere({0, 0, 0}, -1.0, {1, 1, 1, 1});
  d.Capsule({0, 0, 0}, {0, 0, 0}, 0.5, {1, 1, 1, 1});  // zero length: two spheres, no cylinder
  d.Plane({0, 0, 0}, {0, 0, 0}, 10, {1, 1, 1, 1});
  d.Mesh({{0, 0, 0}, {1, 0, 0}}, {1, 1, 1, 1});  // not a whole triangle
  Draw(d, kFront);
  const DrawCounts& c = scene_->last_counts();
  EXPECT_EQ(c.skipped, 3);
  EXPECT_EQ(c.spheres, 2);
  EXPECT_EQ(c.cylinders, 0);
  EXPECT_EQ(c.triangles, 0);
}

TEST_F(GlSceneTest, MultisamplingOnlySoftensEdges) {
  sdk::DrawList d;
  d.Sphere({0, 0, 0}, 1.0, {0.2, 0.8, 0.2, 1});
  const sdk::Image a = Draw(d, kFront, 96, 64, 0);
  const sdk::Image b = Draw(d, kFront, 96, 64, 8);
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  EXPECT_LE(Difference(At(a, 48, 32), At(b, 48, 32)), 6);
}

TEST_F(GlSceneTest, FarFromTheOriginStaysSharp) {
  // float precision is spent near the target: a small ball a million metres out still draws
  const glm::dvec3 far(1e6, 2e6, 0);
  sdk::DrawList d;
  d.Sphere(far, 0.01, {1, 1, 1, 1});
  const sdk::Camera cam{far + glm::dvec3(0, -0.1, 0), far, {0, 0, 1}, 0.8};
  const sdk::Image im = Draw(d, cam);
  EXPECT_GT(Difference(At(im, 80, 60), Rgb{0, 0, 0}), 60);
}

}  // namespace
}  // namespace choreo::render_gl
