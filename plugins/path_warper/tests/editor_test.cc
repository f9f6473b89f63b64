// The path editor without a viewer: its pick events (press near a control point, moves, the
// release) on a generated walk, what each does to the path, the root path and the plants, and
// the picks it declines.
#include "editor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "choreo/sdk/walk_generator.h"

namespace choreo::path_warper {
namespace {

sdk::Motion Walk() {
  auto walk = sdk::GenerateWalk(sdk::WalkVariant::kForward);
  EXPECT_TRUE(walk.ok()) << walk.status().message();
  return walk.value().motion;
}

// a ray straight down onto the ground point (x, y)
sdk::PickEvent Down(sdk::PickKind kind, const Eigen::Vector2d& at) {
  sdk::PickEvent e;
  e.kind = kind;
  e.ray.origin = {at.x(), at.y(), 10.0};
  e.ray.direction = {0.0, 0.0, -1.0};
  return e;
}

sdk::ProbeValue Read(Editor& editor, const std::string& probe) {
  sdk::Interface iface;
  editor.DescribeInterface(iface);
  sdk::ProbeValue v;
  for (const sdk::Probe& p : iface.probes) {
    if (p.name == probe) p.read({}, v);
  }
  return v;
}

std::vector<Eigen::Vector2d> RootPath(Editor& editor) {
  const sdk::ProbeValue v = Read(editor, "root_path");
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i + 1 < v.data.size(); i += 2) out.emplace_back(v.data[i], v.data[i + 1]);
  return out;
}

// the largest distance of a constrained foot point from its target, for the editor's current
// path, measured on its current motion
double TargetError(const Editor& editor) {
  auto warped = editor.warper().Apply(editor.path());
  EXPECT_TRUE(warped.ok()) << warped.status().message();
  auto constraints = sdk::PlantConstraints(editor.warper().motion());
  auto targets =
      sdk::PlantTargets(editor.warper().motion(), warped.value().transforms, constraints.value());
  EXPECT_TRUE(targets.ok()) << targets.status().message();
  CleanupReport report;
  MeasureTargets(editor.edited(), targets.value(), report);
  return report.max_target_error;
}

class EditorTest : public ::testing::Test {
 protected:
  Editor editor_{Walk(), EditorSettings{}};
};

TEST_F(EditorTest, TheUneditedPathReproducesTheMotionsRootPath) {
  // the identity edit (digest test 1): the root on the ground where the motion has it
  const std::vector<Eigen::Vector2d> root = RootPath(editor_);
  const std::vector<Eigen::Vector3d>& x = editor_.warper().root_positions();
  ASSERT_EQ(root.size(), x.size());
  for (size_t i = 0; i < root.size(); ++i) {
    EXPECT_NEAR((root[i] - x[i].head<2>()).norm(), 0.0, 1e-9) << "frame " << i;
  }
  EXPECT_EQ(Read(editor_, "control_points").shape, (std::vector<int64_t>{6, 2}));
  EXPECT_EQ(Read(editor_, "edits").data, (std::vector<double>{0.0}));
}

TEST_F(EditorTest, ADragMovesThePickedPointWithThePointerAndTheReleaseCleansUp) {
  const std::vector<Eigen::Vector2d> before = editor_.path().control_points();
  const std::vector<Eigen::Vector2d> root_before = RootPath(editor_);
  // press 12 cm off control point 3, then drag the pointer 0.8 m sideways and 0.3 m along
  const Eigen::Vector2d grab = before[3] + Eigen::Vector2d(0.1, -0.07);
  const Eigen::Vector2d delta(0.8, 0.3);
  ASSERT_TRUE(editor_.OnPickEvent(Down(sdk::PickKind::kPress, grab)));
  EXPECT_EQ(Read(editor_, "held").data, (std::vector<double>{3.0}));
  EXPECT_TRUE(editor_.OnPickEvent(Down(sdk::PickKind::kMove, grab + 0.5 * delta)));
  EXPECT_TRUE(editor_.OnPickEvent(Down(sdk::PickKind::kMove, grab + delta)));
  // the point keeps its offset from the pointer; no other point moves
  const std::vector<Eigen::Vector2d>& during = editor_.path().control_points();
  EXPECT_NEAR((during[3] - (before[3] + delta)).norm(), 0.0, 1e-12);
  for (size_t i = 0; i < during.size(); ++i) {
    if (i != 3) {
      EXPECT_EQ(during[i], before[i]) << "control point " << i;
    }
  }
  // live, before the cleanup, the edit has moved the planted feet off their targets
  const double skate = TargetError(editor_);
  EXPECT_GT(skate, 0.01);
  EXPECT_EQ(Read(editor_, "edits").data, (std::vector<double>{0.0}));

  EXPECT_TRUE(editor_.OnPickEvent(Down(sdk::PickKind::kRelease, grab + delta)));
  EXPECT_EQ(Read(editor_, "held").data, (std::vector<double>{-1.0}));
  EXPECT_EQ(Read(editor_, "edits").data, (std::vector<double>{1.0}));
  // the release ran the cleanup: every constrained point within 1 mm of its target (digest
  // test 13), measured independently of the cleanup's own report
  EXPECT_LE(TargetError(editor_), 1e-3) << "before the cleanup: " << skate << " m";
  EXPECT_LE(editor_.cleanup_report().max_target_error, 1e-3);

  // the root followed: control point 3 of 6 is interior, so the ends of the clamped spline, and
  // the first and last frames, stay put (their point and tangent do not depend on it)
  const std::vector<Eigen::Vector2d> root = RootPath(editor_);
  ASSERT_EQ(root.size(), root_before.size());
  EXPECT_NEAR((root.front() - root_before.front()).norm(), 0.0, 1e-9);
  EXPECT_NEAR((root.back() - root_before.back()).norm(), 0.0, 1e-9);
  // in between it moved the way the point went: the largest move is along delta, no longer
  // than it (the spline's basis weights are below 1) and more than a third of it
  double along = 0.0, across = 0.0;
  const Eigen::Vector2d unit = delta.normalized();
  const Eigen::Vector2d side(-unit.y(), unit.x());
  for (size_t i = 0; i < root.size(); ++i) {
    const Eigen::Vector2d moved = root[i] - root_before[i];
    if (moved.dot(unit) > along) {
      along = moved.dot(unit);
      across = std::abs(moved.dot(side));
    }
  }
  EXPECT_GT(along, delta.norm() / 3.0);
  EXPECT_LT(along, delta.norm());
  EXPECT_LT(across, 0.2 * along);
}

TEST(Editor, LiveCleanupRestoresThePlantsAtEveryMove) {
  EditorSettings s;
  s.live_cleanup = true;
  Editor editor(Walk(), s);
  const Eigen::Vector2d grab = editor.path().control_points()[2];
  ASSERT_TRUE(editor.OnPickEvent(Down(sdk::PickKind::kPress, grab)));
  for (int k = 1; k <= 3; ++k) {
    ASSERT_TRUE(editor.OnPickEvent(Down(sdk::PickKind::kMove, grab + Eigen::Vector2d(0.3 * k, 0))));
    // mid-drag, the feet are already on their targets (without it they skate: see above)
    EXPECT_LE(TargetError(editor), 1e-3) << "move " << k;
  }
  EXPECT_EQ(editor.edits(), 0);
  ASSERT_TRUE(editor.OnPickEvent(Down(sdk::PickKind::kRelease, grab + Eigen::Vector2d(0.9, 0))));
  EXPECT_EQ(editor.edits(), 1);
}

TEST_F(EditorTest, MovingThePointBackRestoresTheRootPath) {
  const std::vector<Eigen::Vector2d> root_before = RootPath(editor_);
  const Eigen::Vector2d home = editor_.path().control_points()[2];
  ASSERT_TRUE(editor_.MoveControlPoint(2, home + Eigen::Vector2d(-0.6, 0.4), true).ok());
  ASSERT_TRUE(editor_.MoveControlPoint(2, home, true).ok());
  const std::vector<Eigen::Vector2d> root = RootPath(editor_);
  for (size_t i = 0; i < root.size(); ++i) {
    EXPECT_NEAR((root[i] - root_before[i]).norm(), 0.0, 1e-9) << "frame " << i;
  }
}

TEST_F(EditorTest, APressAwayFromEveryPointIsDeclinedAndMovesNothing) {
  const std::vector<Eigen::Vector2d> before = editor_.path().control_points();
  // 0.3 m from the nearest control point, beyond the default pick radius of 0.25 m
  const Eigen::Vector2d away = before[3] + Eigen::Vector2d(0.3, 0.0);
  double nearest = 1e9;
  for (const Eigen::Vector2d& p : before) nearest = std::min(nearest, (p - away).norm());
  ASSERT_GT(nearest, 0.25);
  EXPECT_FALSE(editor_.OnPickEvent(Down(sdk::PickKind::kPress, away)));
  EXPECT_FALSE(editor_.OnPickEvent(Down(sdk::PickKind::kMove, away + Eigen::Vector2d(1.0, 0.0))));
  EXPECT_FALSE(editor_.OnPickEvent(Down(sdk::PickKind::kRelease, away)));
  EXPECT_FALSE(editor_.OnPickEvent(Down(sdk::PickKind::kClick, before[3])));
  EXPECT_EQ(editor_.path().control_points(), before);
  EXPECT_EQ(editor_.edits(), 0);
  // a ray that never meets the ground picks nothing, even straight above a point
  sdk::PickRay up;
  up.origin = {before[3].x(), before[3].y(), 1.0};
  up.direction = {0.0, 0.0, 1.0};
  EXPECT_FALSE(editor_.PickControlPoint(up).has_value());
}

TEST(Editor, TheNearestPointWithinTheRadiusIsPicked) {
  EditorSettings s;
  s.pick_radius = 50.0;  // every point is in range
  Editor editor(Walk(), s);
  const std::vector<Eigen::Vector2d>& p = editor.path().control_points();
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    // 40% of the way from point i to point i + 1 is nearer to i; 60% to i + 1
    EXPECT_EQ(
        editor.PickControlPoint(Down(sdk::PickKind::kPress, p[i] + 0.4 * (p[i + 1] - p[i])).ray),
        static_cast<int>(i));
    EXPECT_EQ(
        editor.PickControlPoint(Down(sdk::PickKind::kPress, p[i] + 0.6 * (p[i + 1] - p[i])).ray),
        static_cast<int>(i + 1));
  }
}

TEST_F(EditorTest, TheActionRefusesBadArgumentsNamingItself) {
  sdk::Interface iface;
  editor_.DescribeInterface(iface);
  const sdk::Action* move = nullptr;
  for (const sdk::Action& a : iface.actions) {
    if (a.name == "move_control_point") move = &a;
  }
  ASSERT_NE(move, nullptr);
  const double half[] = {1.5, 0.0, 0.0};
  sdk::Status s = move->apply({}, half);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("move_control_point takes (index, x, y)"), std::string::npos);
  const double missing[] = {9.0, 0.0, 0.0};
  s = move->apply({}, missing);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("control point 9 does not exist (the path has 6)"), std::string::npos);
  EXPECT_EQ(editor_.edits(), 0);
}

}  // namespace
}  // namespace choreo::path_warper
