// The tracer, checked by what a frame must show rather than by a stored picture: the object lands
// in the pixels the camera puts it in, its shadow falls on the side away from the sun, and the
// image does not depend on the thread count.
#include "tracer.h"

#include <gtest/gtest.h>

namespace choreo::render_embree {
namespace {

struct Rgb {
  int r, g, b;
};

Rgb At(const sdk::Image& im, int x, int y) {
  const uint8_t* p = &im.rgba[(static_cast<size_t>(y) * im.width + x) * 4];
  return {p[0], p[1], p[2]};
}

int Brightness(const Rgb& c) { return c.r + c.g + c.b; }

sdk::DrawList RedBallOnGround() {
  sdk::DrawList d;
  d.Plane({0, 0, 0}, {0, 0, 1}, 40, {0.6, 0.6, 0.6, 1});
  d.Sphere({0, 0, 1}, 1.0, {0.9, 0.1, 0.1, 1});
  return d;
}

sdk::Image Render(Tracer& t, const sdk::DrawList& d, const sdk::Camera& cam, int w = 160, int h = 120) {
  sdk::Image im;
  im.width = w;
  im.height = h;
  EXPECT_TRUE(t.Render(d, cam, im).ok());
  return im;
}

TEST(Tracer, TheBallIsWhereTheCameraLooks) {
  TracerSettings s;
  Tracer t(s);
  sdk::Camera cam{{0, -8, 3}, {0, 0, 1}, {0, 0, 1}, 0.8};
  sdk::Image im = Render(t, RedBallOnGround(), cam);
  const Rgb centre = At(im, 80, 60);
  EXPECT_GT(centre.r, 2 * centre.g);  // red, lit
  EXPECT_GT(centre.r, 60);
  // the top corners see sky (blue-ish), the bottom corners ground (grey)
  const Rgb sky = At(im, 2, 2), ground = At(im, 2, 117);
  EXPECT_GT(sky.b, sky.r);
  EXPECT_LT(std::abs(ground.r - ground.b), 40);
  // a blank or uniform frame fails: the ball differs from both
  EXPECT_GT(std::abs(centre.r - sky.r) + std::abs(centre.g - sky.g), 60);
}

TEST(Tracer, ShadowFallsAwayFromTheSun) {
  TracerSettings s;
  s.sun = {1.0, 0.0, 1.0};  // the sun stands in +x: the shadow lies towards −x
  s.grid = false;
  Tracer t(s);
  // looking straight down at the ground around the ball
  sdk::Camera cam{{0, 0, 12}, {0, 0, 0}, {0, 1, 0}, 0.9};
  sdk::Image im = Render(t, RedBallOnGround(), cam, 200, 200);
  // ground 2 m from the ball's foot on either side along x, in image coordinates
  const double px_per_m = 100.0 / (12.0 * std::tan(0.45));
  const int left = static_cast<int>(100 - 2.0 * px_per_m), right = static_cast<int>(100 + 2.0 * px_per_m);
  const int shadow = Brightness(At(im, left, 100)), lit = Brightness(At(im, right, 100));
  EXPECT_LT(shadow, lit * 0.75) << "shadow " << shadow << " lit " << lit;
  TracerSettings no_shadows = s;
  no_shadows.shadows = false;
  Tracer u(no_shadows);
  sdk::Image flat = Render(u, RedBallOnGround(), cam, 200, 200);
  EXPECT_NEAR(Brightness(At(flat, left, 100)), Brightness(At(flat, right, 100)), 6);
}

TEST(Tracer, ImageDoesNotDependOnTheThreadCount) {
  TracerSettings one;
  one.threads = 1;
  one.samples = 4;
  TracerSettings two = one;
  two.threads = 2;
  Tracer a(one), b(two);
  sdk::Camera cam{{3, -6, 3}, {0, 0, 1}, {0, 0, 1}, 0.8};
  sdk::DrawList d = RedBallOnGround();
  d.Capsule({-2, 1, 0.3}, {2, 1.5, 0.3}, 0.3, {0.2, 0.5, 0.9, 1});
  d.Box({2, -1, 0.5}, {0.5, 0.5, 0.5}, glm::angleAxis(0.4, glm::dvec3(0, 0, 1)), {0.3, 0.8, 0.3, 1});
  d.Cylinder({-2, -1, 0}, {-2, -1, 1.5}, 0.4, {0.8, 0.8, 0.2, 1});
  EXPECT_EQ(Render(a, d, cam).rgba, Render(b, d, cam).rgba);
  EXPECT_EQ(a.last_ray_count(), 160u * 120u * 4u);
}

TEST(Tracer, RefusesAbsurdSizes) {
  Tracer t(TracerSettings{});
  sdk::Image im;
  im.width = 100000;
  im.height = 10;
  sdk::Status s = t.Render(RedBallOnGround(), sdk::Camera{}, im);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("out of range [1, 16384]"), std::string::npos);
}

}  // namespace
}  // namespace choreo::render_embree
