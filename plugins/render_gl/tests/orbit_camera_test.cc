// The orbit camera starts where the scene put it, orbits, pans and zooms as documented, and its
// pixel maths agrees with the matrices OpenGL draws with, so picks and labels land on what is
// drawn.
#include "orbit_camera.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace choreo::render_gl {
namespace {

const sdk::Camera kStart{{4.0, -6.0, 3.0}, {0.5, 0.2, 0.4}, {0.0, 0.0, 1.0}, 0.8};

void ExpectNear(const glm::dvec3& a, const glm::dvec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(OrbitCamera, StartsAtTheGivenCamera) {
  const sdk::Camera c = OrbitCamera(kStart).camera();
  ExpectNear(c.eye, kStart.eye, 1e-12);
  ExpectNear(c.target, kStart.target, 0.0);
  EXPECT_EQ(c.vertical_fov, kStart.vertical_fov);
}

TEST(OrbitCamera, OrbitKeepsTheTargetTheDistanceAndTheHeightOfAHorizontalDrag) {
  OrbitCamera cam(kStart);
  const double d0 = glm::distance(kStart.eye, kStart.target);
  cam.Orbit(120.0, 0.0);
  const sdk::Camera c = cam.camera();
  ExpectNear(c.target, kStart.target, 0.0);
  EXPECT_NEAR(glm::distance(c.eye, c.target), d0, 1e-12);
  EXPECT_NEAR(c.eye.z, kStart.eye.z, 1e-12);  // a horizontal drag turns about the up axis
  EXPECT_GT(glm::distance(c.eye, kStart.eye), 0.1);
  // a down drag raises the eye
  cam.Orbit(0.0, 50.0);
  EXPECT_GT(cam.camera().eye.z, c.eye.z);
}

TEST(OrbitCamera, ElevationStopsShortOfThePole) {
  OrbitCamera cam(kStart);
  cam.Orbit(0.0, 1e6);
  const sdk::Camera c = cam.camera();
  const glm::dvec3 dir = glm::normalize(c.eye - c.target);
  EXPECT_LT(dir.z, 1.0);
  EXPECT_GT(dir.z, 0.999);
  // the view basis is still well defined
  EXPECT_GT(glm::length(glm::cross(c.target - c.eye, c.up)), 1e-6);
}

TEST(OrbitCamera, ZoomScalesTheDistanceAndUndoes) {
  OrbitCamera cam(kStart);
  const double d0 = cam.distance();
  cam.Zoom(2.0);
  EXPECT_NEAR(cam.distance(), d0 * 0.85 * 0.85, 1e-12);
  cam.Zoom(-2.0);
  EXPECT_NEAR(cam.distance(), d0, 1e-12);
  ExpectNear(cam.camera().eye, kStart.eye, 1e-12);
}

TEST(OrbitCamera, PanKeepsThePointUnderTheCursor) {
  OrbitCamera cam(kStart);
  const int w = 800, h = 600;
  const auto before = ProjectToPixel(cam.camera(), kStart.target, w, h);
  ASSERT_TRUE(before);
  EXPECT_NEAR(before->x, 400.0, 1e-9);
  EXPECT_NEAR(before->y, 300.0, 1e-9);
  cam.Pan(30.0, -20.0, h);
  const auto after = ProjectToPixel(cam.camera(), kStart.target, w, h);
  ASSERT_TRUE(after);
  EXPECT_NEAR(after->x, 430.0, 1e-9);
  EXPECT_NEAR(after->y, 280.0, 1e-9);
}

TEST(PixelMaths, RaysAndProjectionsAreInverse) {
  const int w = 640, h = 360;
  for (const auto& [x, y] : {std::pair{320.0, 180.0}, {0.5, 0.5}, {639.0, 12.0}, {100.25, 300.0}}) {
    const sdk::PickRay ray = RayThroughPixel(kStart, x, y, w, h);
    EXPECT_NEAR(glm::length(ray.direction), 1.0, 1e-12);
    ExpectNear(ray.origin, kStart.eye, 0.0);
    const auto back = ProjectToPixel(kStart, ray.origin + 7.0 * ray.direction, w, h);
    ASSERT_TRUE(back);
    EXPECT_NEAR(back->x, x, 1e-9);
    EXPECT_NEAR(back->y, y, 1e-9);
  }
  // the centre looks at the target; a point behind the eye has no pixel
  const sdk::PickRay centre = RayThroughPixel(kStart, w / 2.0, h / 2.0, w, h);
  ExpectNear(centre.direction, glm::normalize(kStart.target - kStart.eye), 1e-12);
  EXPECT_FALSE(ProjectToPixel(kStart, kStart.eye - centre.direction, w, h));
}

TEST(PixelMaths, AgreesWithTheMatricesOpenGlDrawsWith) {
  const int w = 640, h = 360;
  const glm::dvec3 origin = kStart.target;
  const glm::dmat4 clip_from_world =
      ProjectionMatrix(kStart, double(w) / h, 0.1, 100.0) * ViewMatrix(kStart, origin);
  for (const glm::dvec3& p : {glm::dvec3(0, 0, 0), glm::dvec3(1, 2, 0.5), glm::dvec3(-1, 0.3, 2)}) {
    const glm::dvec4 clip = clip_from_world * glm::dvec4(p - origin, 1.0);
    const double px = 0.5 * (clip.x / clip.w + 1.0) * w;
    const double py = 0.5 * (1.0 - clip.y / clip.w) * h;  // window rows grow downwards
    const auto expected = ProjectToPixel(kStart, p, w, h);
    ASSERT_TRUE(expected);
    EXPECT_NEAR(px, expected->x, 1e-9);
    EXPECT_NEAR(py, expected->y, 1e-9);
  }
}

}  // namespace
}  // namespace choreo::render_gl
