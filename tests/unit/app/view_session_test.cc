// The host's routing of pick events (ViewSession::Pick): clicks and presses go to the first
// object of any kind that takes them, in scene order; the object that took a press owns the
// drag, so its moves and release reach it alone; a click-only target never holds a drag.
#include "view_session.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "choreo/core/plugin_registry.h"
#include "choreo/core/world.h"
#include "choreo/sdk/controller.h"
#include "choreo/sdk/environment.h"
#include "choreo/sdk/plugin.h"
#include "choreo/sdk/viewer.h"

namespace choreo::app {
namespace {

using core::PluginRegistry;
using core::World;
using ::testing::HasSubstr;

// what every recording target heard, by object name, in order: "name:kind"
std::vector<std::string>& Heard() {
  static std::vector<std::string> heard;
  return heard;
}

const char* KindText(sdk::PickKind kind) {
  switch (kind) {
    case sdk::PickKind::kClick:
      return "click";
    case sdk::PickKind::kPress:
      return "press";
    case sdk::PickKind::kMove:
      return "move";
    case sdk::PickKind::kRelease:
      return "release";
  }
  return "?";
}

constexpr sdk::ParamSpec kGrabParams[] = {
    sdk::String("label", "", "The name recorded with each event."),
    sdk::Real("min_x", "m", 0.0, sdk::kAnyReal,
              "Presses whose ray starts at x ≥ min_x are taken; others are declined."),
};

// takes presses (and so drags) whose ray starts at x >= min_x; records every event it hears.
// Base is sdk::Environment or sdk::Controller: the host asks objects of every kind.
template <class Base>
class Grabber final : public Base, public sdk::PickTarget {
 public:
  Grabber(const sdk::Params& p, sdk::Host&) : label_(p.String("label")), min_x_(p.Real("min_x")) {}
  // a controller's step (nothing to command); an environment has no such hook
  void Compute(const sdk::StepContext&, sdk::StateView, sdk::CommandView) {}
  bool OnPickEvent(const sdk::PickEvent& event) override {
    Heard().push_back(label_ + ":" + KindText(event.kind));
    return event.kind != sdk::PickKind::kClick && event.ray.origin.x >= min_x_;
  }

 protected:
  sdk::Ability* FindAbility(std::string_view id) override {
    if (id == sdk::PickTarget::kAbilityId) return static_cast<sdk::PickTarget*>(this);
    return nullptr;
  }

 private:
  std::string label_;
  double min_x_;
};

// overrides OnPick only, as a click-only target does: the default OnPickEvent routes clicks
class Clicker final : public sdk::Environment, public sdk::PickTarget {
 public:
  Clicker(const sdk::Params&, sdk::Host&) {}
  bool OnPick(const sdk::PickRay& ray) override {
    Heard().push_back("clicker:click@" + std::to_string(static_cast<int>(ray.origin.x)));
    return true;
  }

 protected:
  sdk::Ability* FindAbility(std::string_view id) override {
    if (id == sdk::PickTarget::kAbilityId) return static_cast<sdk::PickTarget*>(this);
    return nullptr;
  }
};

const ChoreoFactory kFactories[] = {
    sdk::MakeFactory<Grabber<sdk::Environment>>("grab_env", kGrabParams, "Takes presses"),
    sdk::MakeFactory<Grabber<sdk::Controller>>("grab_ctl", kGrabParams,
                                               "Takes presses, a controller"),
    sdk::MakeFactory<Clicker>("clicker", "Takes clicks only"),
};
const ChoreoPluginDescriptor kDescriptor = {CHOREO_ABI_VERSION,
                                            sizeof(ChoreoPluginDescriptor),
                                            CHOREO_BUILD_TAG,
                                            "choreo_test.view",
                                            "1.0.0",
                                            kFactories,
                                            3};

PluginRegistry& Registry() {
  static PluginRegistry* reg = [] {
    auto* r = new PluginRegistry();
    (void)r->RegisterBuiltin(&kDescriptor, "<view_session_test>");
    return r;
  }();
  return *reg;
}

// a world of: a clicker, a controller grabbing at x >= 10, an environment grabbing at x >= 0
std::unique_ptr<World> MakeWorld() {
  core::WorldSettings s;
  s.ground = false;
  auto w = World::Create(std::move(s), &Registry());
  EXPECT_TRUE(w.ok()) << w.status().message();
  auto world = std::move(w).value();
  (void)world->Add("choreo_test.view.clicker", "clicker", {}, {});
  (void)world->Add("choreo_test.view.grab_ctl", "ctl",
                   {{"label", std::string("ctl")}, {"min_x", 10.0}}, {});
  (void)world->Add("choreo_test.view.grab_env", "env",
                   {{"label", std::string("env")}, {"min_x", 0.0}}, {});
  const sdk::Status ok = world->Prepare();
  EXPECT_TRUE(ok.ok()) << ok.message();
  return world;
}

sdk::PickEvent Event(sdk::PickKind kind, double x) {
  sdk::PickEvent e;
  e.kind = kind;
  e.ray.origin = {x, 0.0, 5.0};
  return e;
}

class ViewSessionPick : public ::testing::Test {
 protected:
  void SetUp() override { Heard().clear(); }
  std::unique_ptr<World> world_ = MakeWorld();
  ViewSession session_{*world_};
};

TEST_F(ViewSessionPick, APressGoesToTheFirstTakerAndItsDragToItAlone) {
  // x = 12: the controller (second in scene order) takes it; the environment never hears it
  EXPECT_TRUE(session_.Pick(Event(sdk::PickKind::kPress, 12.0)));
  EXPECT_THAT(session_.StatusLine(), HasSubstr("'ctl' took the press"));
  // moves to where the environment would take a press still go to the owner only
  EXPECT_TRUE(session_.Pick(Event(sdk::PickKind::kMove, 1.0)));
  EXPECT_TRUE(session_.Pick(Event(sdk::PickKind::kMove, 2.0)));
  EXPECT_TRUE(session_.Pick(Event(sdk::PickKind::kRelease, 3.0)));
  EXPECT_THAT(session_.StatusLine(), HasSubstr("'ctl' released"));
  EXPECT_EQ(Heard(),
            (std::vector<std::string>{"ctl:press", "ctl:move", "ctl:move", "ctl:release"}));
  // after the release nobody owns a drag: moves and releases are declined and go nowhere
  Heard().clear();
  EXPECT_FALSE(session_.Pick(Event(sdk::PickKind::kMove, 12.0)));
  EXPECT_FALSE(session_.Pick(Event(sdk::PickKind::kRelease, 12.0)));
  EXPECT_TRUE(Heard().empty());
}

TEST_F(ViewSessionPick, AClickOnlyTargetDeclinesPressesAndTakesClicks) {
  // x = 5: the clicker is first but its default OnPickEvent declines the press; the controller
  // declines (x < 10); the environment takes it
  EXPECT_TRUE(session_.Pick(Event(sdk::PickKind::kPress, 5.0)));
  EXPECT_TRUE(session_.Pick(Event(sdk::PickKind::kRelease, 5.0)));
  EXPECT_EQ(Heard(), (std::vector<std::string>{"ctl:press", "env:press", "env:release"}));
  // a click reaches OnPick of the first object, which takes it; nobody else hears it
  Heard().clear();
  EXPECT_TRUE(session_.Pick(Event(sdk::PickKind::kClick, 7.0)));
  EXPECT_EQ(Heard(), (std::vector<std::string>{"clicker:click@7"}));
  EXPECT_THAT(session_.StatusLine(), HasSubstr("'clicker' took the click"));
}

TEST_F(ViewSessionPick, APressNobodyTakesStartsNoDrag) {
  EXPECT_FALSE(session_.Pick(Event(sdk::PickKind::kPress, -1.0)));
  EXPECT_FALSE(session_.Pick(Event(sdk::PickKind::kMove, 20.0)));
  EXPECT_FALSE(session_.Pick(Event(sdk::PickKind::kRelease, 20.0)));
  EXPECT_EQ(Heard(), (std::vector<std::string>{"ctl:press", "env:press"}));
}

TEST_F(ViewSessionPick, ANewPressEndsALostDragFirst) {
  // a release the viewer never saw (the window lost the pointer): the old owner hears it end
  EXPECT_TRUE(session_.Pick(Event(sdk::PickKind::kPress, 12.0)));
  EXPECT_TRUE(session_.Pick(Event(sdk::PickKind::kPress, 1.0)));
  EXPECT_TRUE(session_.Pick(Event(sdk::PickKind::kMove, 2.0)));
  EXPECT_EQ(Heard(), (std::vector<std::string>{"ctl:press", "ctl:release", "ctl:press", "env:press",
                                               "env:move"}));
}

}  // namespace
}  // namespace choreo::app
