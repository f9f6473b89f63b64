// The world's contracts across threads and the plugin boundary: controller waves (a declared read
// orders two controllers, the result is that of scene order for any thread count), reads that
// break the rules stop the run, every plugin call is guarded (an int thrown on a worker thread is
// reported with its object and step), abilities are checked casts, handles carry generations.
// CI also runs this file under ThreadSanitizer (the `tsan` preset).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "choreo/core/world.h"
#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/plugin.h"

namespace choreo::core {
namespace {

using ::testing::HasSubstr;

// a unit mass on a line, pushed by its 'force' slot
class Line final : public sdk::Simulator {
 public:
  Line(const sdk::Params&, sdk::Host&) {}
  sdk::StateLayout Layout() const override { return {1, 1, 0}; }
  std::vector<sdk::CommandSlot> CommandSlots() const override {
    return {{"force", 1, false, 0.0, "Force along the line (N)."}};
  }
  void Accelerations(const sdk::StepContext&, sdk::ConstStateView, std::span<const double> c,
                     std::span<double> a) override {
    a[0] = c[0];
  }
  void Positions(sdk::ConstStateView s, std::vector<glm::dvec3>& out) const override {
    out = {glm::dvec3(s.q[0], 0, 0)};
  }
  glm::dvec3 CenterOfMass(sdk::ConstStateView s) const override { return {s.q[0], 0, 0}; }
};

// a simulator that reads another simulator's state mid-step (against the rules)
class Peeker final : public sdk::Simulator {
 public:
  Peeker(const sdk::Params& p, sdk::Host&) : other_(p.Object("other")) {}
  sdk::StateLayout Layout() const override { return {1, 1, 0}; }
  void Accelerations(const sdk::StepContext& ctx, sdk::ConstStateView, std::span<const double>,
                     std::span<double> a) override {
    a[0] = ctx.world->StateOf(other_.index).q[0];
  }
  void Positions(sdk::ConstStateView s, std::vector<glm::dvec3>& out) const override {
    out = {glm::dvec3(s.q[0], 0, 0)};
  }
  glm::dvec3 CenterOfMass(sdk::ConstStateView s) const override { return {s.q[0], 0, 0}; }

 private:
  sdk::ObjectRef other_;
};

// counts its steps in aux[0] and pushes its line with the count
class Counter final : public sdk::Controller {
 public:
  Counter(const sdk::Params& p, sdk::Host&) : target_(p.Object("target")) {}
  sdk::StateLayout Layout() const override { return {0, 0, 1}; }
  sdk::Status Prepare(sdk::PrepareContext& scene) override {
    auto b = scene.BindCommand(target_, "force");
    if (!b.ok()) return b.status();
    binding_ = b.value();
    return sdk::Status::Ok();
  }
  void Compute(const sdk::StepContext&, sdk::StateView state, sdk::CommandView commands) override {
    state.aux[0] += 1.0;
    commands[binding_][0] = state.aux[0];
  }

 private:
  sdk::ObjectRef target_;
  sdk::CommandBinding binding_;
};

// copies its leader's count of this step into aux[0] and its own line's force; `declare` = false
// reads the leader through the validated reference's index without declaring it
class Follower final : public sdk::Controller {
 public:
  Follower(const sdk::Params& p, sdk::Host&)
      : target_(p.Object("target")), leader_(p.Object("leader")), declare_(p.Bool("declare")) {}
  sdk::StateLayout Layout() const override { return {0, 0, 1}; }
  sdk::Status Prepare(sdk::PrepareContext& scene) override {
    auto b = scene.BindCommand(target_, "force");
    if (!b.ok()) return b.status();
    binding_ = b.value();
    leader_index_ = leader_.index;
    if (declare_) {
      auto i = scene.IndexOf(leader_);
      if (!i.ok()) return i.status();
      leader_index_ = i.value();
    }
    return sdk::Status::Ok();
  }
  void Compute(const sdk::StepContext& ctx, sdk::StateView state,
               sdk::CommandView commands) override {
    state.aux[0] = ctx.world->StateOf(leader_index_).aux[0];
    commands.Slot("force")[0] = state.aux[0];
  }

 private:
  sdk::ObjectRef target_, leader_;
  bool declare_;
  uint32_t leader_index_ = 0;
  sdk::CommandBinding binding_;
};

// an environment that tries to bind a command slot (only controllers may)
class Binder final : public sdk::Environment {
 public:
  Binder(const sdk::Params& p, sdk::Host&) : target_(p.Object("target")) {}
  sdk::Status Prepare(sdk::PrepareContext& scene) override {
    return scene.BindCommand(target_, "force").status();
  }

 private:
  sdk::ObjectRef target_;
};

constexpr sdk::ParamSpec kTargetParams[] = {
    sdk::ObjectParam("target", "simulator", "The line to push."),
};
constexpr sdk::ParamSpec kPeekerParams[] = {
    sdk::ObjectParam("other", "simulator", "The simulator it reads."),
};
constexpr sdk::ParamSpec kFollowerParams[] = {
    sdk::ObjectParam("target", "simulator", "The line to push."),
    sdk::ObjectParam("leader", "controller", "The counter it copies."),
    sdk::Bool("declare", true, "Declare the read with PrepareContext::IndexOf."),
};
const ChoreoFactory kFactories[] = {
    sdk::MakeFactory<Line>("line", "A unit mass on a line"),
    sdk::MakeFactory<Peeker>("peeker", kPeekerParams, "Reads another simulator mid-step"),
    sdk::MakeFactory<Counter>("counter", kTargetParams, "Counts steps"),
    sdk::MakeFactory<Follower>("follower", kFollowerParams, "Copies a counter"),
    sdk::MakeFactory<Binder>("binder", kTargetParams, "Binds a slot from an environment"),
};
const ChoreoPluginDescriptor kDescriptor = {CHOREO_ABI_VERSION,
                                            sizeof(ChoreoPluginDescriptor),
                                            CHOREO_BUILD_TAG,
                                            "choreo_test.threads",
                                            "1.0.0",
                                            kFactories,
                                            5};

PluginRegistry& Registry() {
  static PluginRegistry* reg = [] {
    auto* r = new PluginRegistry();
    r->LoadSearchPath(
        {CHOREO_BUILD_PLUGIN_DIR, std::string(CHOREO_TEST_PLUGIN_DIR) + "/faulty.so"});
    (void)r->RegisterBuiltin(&kDescriptor, "<world_threads_test>");
    return r;
  }();
  return *reg;
}

std::unique_ptr<World> MakeWorld(int threads) {
  WorldSettings s;
  s.ground = false;
  s.dt = 0.01;
  s.threads = threads;
  auto w = World::Create(std::move(s), &Registry());
  EXPECT_TRUE(w.ok()) << w.status().message();
  return std::move(w).value();
}

sdk::ObjectRef Ref(const std::string& name) { return sdk::ObjectRef{.name = name}; }

// `pairs` independent groups of two lines, a counter and a follower each: within a group the
// follower reads the counter (one wave after it), across groups everything may run in parallel
std::unique_ptr<World> Groups(int threads, int pairs) {
  auto w = MakeWorld(threads);
  for (int g = 0; g < pairs; ++g) {
    const std::string n = std::to_string(g);
    (void)w->Add("choreo_test.threads.line", "a" + n, {}, {});
    (void)w->Add("choreo_test.threads.line", "b" + n, {}, {});
    (void)w->Add("choreo_test.threads.counter", "c" + n, {{"target", Ref("a" + n)}}, {});
    (void)w->Add("choreo_test.threads.follower", "f" + n,
                 {{"target", Ref("b" + n)}, {"leader", Ref("c" + n)}}, {});
  }
  return w;
}

TEST(WorldThreads, ADeclaredReadSeesTheLeadersValueOfThisStep) {
  for (int threads : {1, 4}) {
    auto w = Groups(threads, 1);
    ASSERT_TRUE(w->Step(10).ok());
    const uint32_t c = w->Find("c0").value(), f = w->Find("f0").value();
    EXPECT_EQ(w->StateOf(c).aux[0], 10.0) << threads << " threads";
    // scene order: the follower runs after the counter, so it copies this step's count
    EXPECT_EQ(w->StateOf(f).aux[0], 10.0) << threads << " threads";
    // both lines were pushed by the same forces 1, 2, ..., 10
    EXPECT_EQ(w->StateOf(w->Find("a0").value()).v[0], w->StateOf(w->Find("b0").value()).v[0]);
  }
}

TEST(WorldThreads, ParallelWavesGiveTheHashOfOneThread) {
  auto one = Groups(1, 16);
  auto four = Groups(4, 16);
  ASSERT_TRUE(one->Step(200).ok());
  ASSERT_TRUE(four->Step(200).ok());
  EXPECT_EQ(one->StateHash(), four->StateHash());
  EXPECT_EQ(four->StateOf(four->Find("f15").value()).aux[0], 200.0);
}

TEST(WorldThreads, AnUndeclaredReadOfAnotherControllerStopsTheRun) {
  for (int threads : {1, 2}) {
    auto w = MakeWorld(threads);
    (void)w->Add("choreo_test.threads.line", "a", {}, {});
    (void)w->Add("choreo_test.threads.line", "b", {}, {});
    (void)w->Add("choreo_test.threads.counter", "c", {{"target", Ref("a")}}, {});
    (void)w->Add("choreo_test.threads.follower", "f",
                 {{"target", Ref("b")}, {"leader", Ref("c")}, {"declare", false}}, {});
    sdk::Status s = w->Step(3);
    ASSERT_FALSE(s.ok());
    EXPECT_THAT(s.message(),
                HasSubstr("controller 'f' (choreo_test.threads.follower, plugin 1.0.0) "
                          "read the state of controller 'c' (choreo_test.threads."
                          "counter, plugin 1.0.0) at step 0: controllers may read "
                          "another controller's state only after declaring it with "
                          "PrepareContext::IndexOf"));
    EXPECT_EQ(w->step_count(), 0);
  }
}

TEST(WorldThreads, ASimulatorReadingAnotherSimulatorStopsTheRun) {
  auto w = MakeWorld(2);
  (void)w->Add("choreo_test.threads.line", "a", {}, {});
  (void)w->Add("choreo_test.threads.peeker", "p", {{"other", Ref("a")}}, {});
  sdk::Status s = w->Step(1);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(),
              HasSubstr("simulator 'p' (choreo_test.threads.peeker, plugin 1.0.0) read "
                        "the state of simulator 'a'"));
  EXPECT_THAT(s.message(), HasSubstr("simulators advance in parallel"));
}

TEST(WorldThreads, OnlyControllersBindCommandSlots) {
  auto w = MakeWorld(1);
  (void)w->Add("choreo_test.threads.line", "a", {}, {});
  (void)w->Add("choreo_test.threads.binder", "env", {{"target", Ref("a")}}, {});
  sdk::Status s = w->Prepare();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("only controllers bind command slots; this object is an "
                                     "environment"));
}

TEST(WorldThreads, AnIntThrownOnAWorkerIsReportedWithItsObjectAndStep) {
  auto w = MakeWorld(2);
  for (int k = 0; k < 3; ++k)
    (void)w->Add("choreo_test.threads.line", "a" + std::to_string(k), {}, {});
  (void)w->Add("choreo_test.faulty.throw_int", "bad", {{"throw_after", 0.105}}, {});
  sdk::Status s = w->Step(100);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(),
              HasSubstr("simulator 'bad' (choreo_test.faulty.throw_int, plugin 0.0.1): "
                        "its step threw at step 11 an exception not derived from "
                        "std::exception"));
  EXPECT_EQ(w->step_count(), 11);
  // the world keeps its state and refuses to step on
  EXPECT_FALSE(w->Step(1).ok());
  EXPECT_EQ(w->step_count(), 11);
}

TEST(WorldThreads, AnIntThrownByAControllerInAParallelWaveIsReported) {
  auto w = MakeWorld(2);
  (void)w->Add("choreo_test.threads.line", "a", {}, {});
  (void)w->Add("choreo_test.threads.counter", "c", {{"target", Ref("a")}}, {});
  (void)w->Add("choreo_test.faulty.throw_int_controller", "bad", {{"throw_after", 0.055}}, {});
  sdk::Status s = w->Step(10);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(),
              HasSubstr("controller 'bad' (choreo_test.faulty.throw_int_controller, plugin 0.0.1): "
                        "Compute threw at step 6 an exception not derived from std::exception"));
}

TEST(WorldThreads, AWrongAbilityIsAnErrorNotACast) {
  auto w = MakeWorld(1);
  (void)w->Add("choreo_test.faulty.wrong_ability", "odd", {}, {});
  ASSERT_TRUE(w->Prepare().ok());
  sdk::Object* odd = w->ObjectAt(w->Find("odd").value());
  try {
    (void)odd->As<sdk::CharacterAbility>();
    FAIL() << "As<CharacterAbility>() accepted an interface of another type";
  } catch (const sdk::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("ability 'choreo.ability.character': the object (a "
                                    "(anonymous namespace)::WrongAbility) returned an interface "
                                    "that is not a choreo::sdk::CharacterAbility"));
  }
  // a controller asking for it is refused at create, with the object named
  auto w2 = MakeWorld(1);
  (void)w2->Add("choreo_test.faulty.wrong_ability", "odd", {}, {});
  (void)w2->Add("choreo.articulated.pd", "pd", {{"target", Ref("odd")}}, {});
  sdk::Status s = w2->Prepare();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("object 'pd' (choreo.articulated.pd"));
  EXPECT_THAT(s.message(), HasSubstr("returned an interface that is not a "
                                     "choreo::sdk::CharacterAbility"));
}

TEST(WorldThreads, AHandleFromAnotherWorldIsStale) {
  auto a = MakeWorld(1);
  auto b = MakeWorld(1);
  auto ha = a->Add("choreo_test.threads.line", "x", {}, {});
  auto hb = b->Add("choreo_test.threads.line", "x", {}, {});
  ASSERT_TRUE(ha.ok() && hb.ok());
  EXPECT_NE(ha.value().generation, hb.value().generation);
  EXPECT_TRUE(a->Resolve(ha.value()).ok());
  auto wrong = b->Resolve(ha.value());
  ASSERT_FALSE(wrong.ok());
  EXPECT_THAT(wrong.status().message(), HasSubstr("it belongs to another world"));
  // a parameter given a handle of another world is refused by validation
  (void)b->Add("choreo_test.threads.counter", "c",
               {{"target", sdk::ObjectRef{ha.value().index, ha.value().generation, "x"}}}, {});
  sdk::Status s = b->Prepare();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("parameter 'target': stale object handle"));
}

}  // namespace
}  // namespace choreo::core
