// The world: validation in one pass, the step order's invariants, snapshots, determinism across
// thread counts, the NaN guard, recording, live parameters and command-slot ownership.
#include "choreo/core/world.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "choreo/sdk/plugin.h"

namespace choreo::core {
namespace {

using ::testing::HasSubstr;

// ---- a simulator with a single-writer slot and a controller that writes it (in-process) ----

class Cart final : public sdk::Simulator {
 public:
  Cart(const sdk::Params&, sdk::Host&) {}
  sdk::StateLayout Layout() const override { return {1, 1, 0}; }
  std::vector<sdk::CommandSlot> CommandSlots() const override {
    return {{"force", 1, false, 0.0, "Force along x (N)."}};
  }
  void Accelerations(const sdk::StepContext&, sdk::ConstStateView, std::span<const double> c,
                     std::span<double> a) override {
    a[0] = c[0];  // unit mass
  }
  void Positions(sdk::ConstStateView s, std::vector<glm::dvec3>& out) const override {
    out = {glm::dvec3(s.q[0], 0, 0)};
  }
  glm::dvec3 CenterOfMass(sdk::ConstStateView s) const override { return {s.q[0], 0, 0}; }
};

class Pusher final : public sdk::Controller {
 public:
  Pusher(const sdk::Params& p, sdk::Host&) : target_(p.Object("target")), force_(p.Real("force")) {}
  sdk::Status Prepare(sdk::PrepareContext& scene) override {
    auto b = scene.BindCommand(target_, "force");
    if (!b.ok()) return b.status();
    binding_ = b.value();
    return sdk::Status::Ok();
  }
  void Compute(const sdk::StepContext&, sdk::StateView, sdk::CommandView commands) override {
    commands[binding_][0] = force_;
  }

 private:
  sdk::ObjectRef target_;
  double force_;
  sdk::CommandBinding binding_;
};

constexpr sdk::ParamSpec kPusherParams[] = {
    sdk::ObjectParam("target", "simulator", "Cart to push."),
    sdk::Real("force", "N", 1.0, {-1e3, 1e3}, "Force."),
};
const ChoreoFactory kFactories[] = {
    sdk::MakeFactory<Cart>("cart", "A unit mass on a line, driven by its 'force' slot"),
    sdk::MakeFactory<Pusher>("pusher", kPusherParams, "Writes a constant force", "target=@cart",
                             "cart=choreo_test.world.cart"),
};
const ChoreoPluginDescriptor kDescriptor = {CHOREO_ABI_VERSION, sizeof(ChoreoPluginDescriptor),
                                            CHOREO_BUILD_TAG, "choreo_test.world", "1.0.0",
                                            kFactories, 2};

PluginRegistry& Registry() {
  static PluginRegistry* reg = [] {
    auto* r = new PluginRegistry();
    r->LoadSearchPath({CHOREO_BUILD_PLUGIN_DIR, std::string(CHOREO_TEST_PLUGIN_DIR) + "/faulty.so"});
    (void)r->RegisterBuiltin(&kDescriptor, "<world_test>");
    return r;
  }();
  return *reg;
}

std::unique_ptr<World> MakeWorld(WorldSettings s = {}) {
  auto w = World::Create(std::move(s), &Registry());
  EXPECT_TRUE(w.ok()) << w.status().message();
  return std::move(w).value();
}

std::map<std::string, sdk::Value> Chain(int masses, double stiffness = 100.0, double damping = 0.1) {
  return {{"masses", int64_t{masses}}, {"stiffness", stiffness}, {"damping", damping}};
}

double Energy(World& w, uint32_t index) {
  return w.ReadProbe(index, "energy").value().data[0];
}

TEST(World, ValidatesEverythingAtOnceWithScriptLines) {
  auto w = MakeWorld();
  (void)w->Add("choreo.particles.spring_chain", "a", {{"stifness", 3.0}}, {"scene.py", 4});
  (void)w->Add("choreo.particles.spring_chian", "b", {}, {"scene.py", 5});
  (void)w->Add("choreo.particles.spring_chain", "c", {{"masses", int64_t{1}}, {"mass", -1.0}},
               {"scene.py", 6});
  sdk::Status s = w->Prepare();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("scene.py:4: object 'a'"));
  EXPECT_THAT(s.message(), HasSubstr("unknown parameter 'stifness'; did you mean 'stiffness'?"));
  EXPECT_THAT(s.message(), HasSubstr("scene.py:5: object 'b'"));
  EXPECT_THAT(s.message(), HasSubstr("did you mean 'choreo.particles.spring_chain'?"));
  EXPECT_THAT(s.message(), HasSubstr("scene.py:6: object 'c'"));
  EXPECT_THAT(s.message(), HasSubstr("parameter 'masses' = 1 is out of range [2, 10000000]"));
  EXPECT_THAT(s.message(), HasSubstr("parameter 'mass' = -1 is out of range"));
  EXPECT_THAT(s.message(), HasSubstr("no object was created"));
  EXPECT_FALSE(w->prepared());
}

TEST(World, DuplicateNamesAndMissingTargetsAreReported) {
  auto w = MakeWorld();
  (void)w->Add("choreo_test.world.cart", "x", {}, {});
  (void)w->Add("choreo_test.world.cart", "x", {}, {});
  (void)w->Add("choreo_test.world.pusher", "p", {{"target", std::string("y")}}, {});
  sdk::Status s = w->Prepare();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("object name 'x' is used twice"));
  EXPECT_THAT(s.message(), HasSubstr("parameter 'target': no object named 'y'"));
}

TEST(World, SemiImplicitEulerFreeFallMatchesTheDiscreteClosedForm) {
  // without ground or springs doing work (a chain falling rigidly), z_n = z_0 − g·h²·n(n+1)/2
  WorldSettings s;
  s.ground = false;
  s.dt = 0.01;
  auto w = MakeWorld(s);
  (void)w->Add("choreo.particles.spring_chain", "chain", Chain(3), {});
  ASSERT_TRUE(w->Step(100).ok());
  const auto st = w->StateOf(0);
  const double n = 100;
  EXPECT_NEAR(st.q[2], 1.0 - 9.81 * 0.01 * 0.01 * n * (n + 1) / 2, 1e-12);
  EXPECT_NEAR(st.v[2], -9.81 * 0.01 * n, 1e-12);
  EXPECT_NEAR(w->time(), 1.0, 1e-12);
}

TEST(World, SnapshotRestoreIsBitIdentical) {
  WorldSettings s;
  s.integrator = "choreo.integrators.rk4";
  auto w = MakeWorld(s);
  (void)w->Add("choreo.particles.spring_chain", "chain", Chain(12), {});
  ASSERT_TRUE(w->Step(50).ok());
  const std::string snap = w->Snapshot();
  ASSERT_TRUE(w->Step(200).ok());
  const uint64_t first = w->StateHash();
  ASSERT_TRUE(w->Restore(snap).ok());
  ASSERT_TRUE(w->Step(200).ok());
  EXPECT_EQ(first, w->StateHash());
}

TEST(World, RestoreRefusesAnotherScenesSnapshot) {
  auto a = MakeWorld();
  (void)a->Add("choreo.particles.spring_chain", "chain", Chain(4), {});
  ASSERT_TRUE(a->Prepare().ok());
  auto b = MakeWorld();
  (void)b->Add("choreo.particles.spring_chain", "chain", Chain(5), {});
  sdk::Status s = b->Restore(a->Snapshot());
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("different scene"));
  EXPECT_THAT(b->Restore("garbage").message(), HasSubstr("not a Choreo snapshot"));
}

TEST(World, ThreadCountDoesNotChangeAnyBit) {
  uint64_t hashes[3];
  const int threads[3] = {1, 2, 4};
  for (int k = 0; k < 3; ++k) {
    WorldSettings s;
    s.threads = threads[k];
    auto w = MakeWorld(s);
    for (int c = 0; c < 8; ++c) {
      auto p = Chain(6 + c);
      p["start"] = glm::dvec3(0, c, 1.0 + 0.1 * c);
      (void)w->Add("choreo.particles.spring_chain", "chain" + std::to_string(c), p, {});
    }
    ASSERT_TRUE(w->Step(500).ok());
    hashes[k] = w->StateHash();
  }
  EXPECT_EQ(hashes[0], hashes[1]);
  EXPECT_EQ(hashes[0], hashes[2]);
}

TEST(World, Rk4ConservesTheEnergyOfAnUndampedChain) {
  WorldSettings s;
  s.ground = false;
  s.integrator = "choreo.integrators.rk4";
  auto w = MakeWorld(s);
  auto p = Chain(8, 200.0, 0.0);
  p["direction"] = glm::dvec3(1, 0, 0.5);  // not at rest: the springs start stretched
  p["spacing"] = 0.1;
  (void)w->Add("choreo.particles.spring_chain", "chain", p, {});
  ASSERT_TRUE(w->Prepare().ok());
  // start with a stretch so the springs oscillate
  auto q = w->StateOf(0).q;
  std::vector<double> stretched(q.begin(), q.end());
  for (size_t i = 0; i < stretched.size(); i += 3) stretched[i] *= 1.2;
  ASSERT_TRUE(w->ApplyAction(0, "set_q", stretched).ok());
  const double e0 = Energy(*w, 0);
  ASSERT_TRUE(w->Step(1000).ok());
  EXPECT_NEAR(Energy(*w, 0), e0, 1e-6 * std::fabs(e0));
}

TEST(World, ImplicitEulerStaysStableWhereSemiImplicitExplodes) {
  // ω·h = sqrt(2k/m)·h ≈ 45 ≫ 2, far beyond the explicit stability limit
  for (const char* id : {"choreo.integrators.implicit_euler", "choreo.integrators.semi_implicit_euler"}) {
    WorldSettings s;
    s.ground = false;
    s.gravity = {0, 0, 0};
    s.dt = 0.01;
    s.integrator = id;
    auto w = MakeWorld(s);
    (void)w->Add("choreo.particles.spring_chain", "stiff", Chain(100, 1e6, 0.0), {});
    ASSERT_TRUE(w->Prepare().ok());
    auto q = w->StateOf(0).q;
    std::vector<double> kicked(q.begin(), q.end());
    kicked[3 * 50 + 2] += 0.01;
    ASSERT_TRUE(w->ApplyAction(0, "set_q", kicked).ok());
    sdk::Status ok = w->Step(200);
    if (std::string(id).find("implicit_euler") != std::string::npos &&
        std::string(id).find("semi") == std::string::npos) {
      EXPECT_TRUE(ok.ok()) << ok.message();
      // backward Euler only removes energy
      EXPECT_LE(Energy(*w, 0), 0.5 * 1e6 * 0.01 * 0.01 * 2);
    } else {
      EXPECT_FALSE(ok.ok());
      EXPECT_THAT(ok.message(), HasSubstr("simulator 'stiff'"));
    }
  }
}

TEST(World, NanGuardStopsAtTheFirstBadStepAndKeepsTheRecording) {
  const std::string path = ::testing::TempDir() + "/nan.chrec";
  WorldSettings s;
  s.dt = 0.01;
  auto w = MakeWorld(s);
  (void)w->Add("choreo_test.faulty.nan", "bad", {{"nan_after", 0.1}}, {});
  ASSERT_TRUE(w->Record(path, 1).ok());
  sdk::Status ok = w->RunUntil(1.0);
  ASSERT_FALSE(ok.ok());
  EXPECT_THAT(ok.message(), HasSubstr("simulator 'bad' (choreo_test.faulty.nan"));
  EXPECT_THAT(ok.message(), HasSubstr("non-finite value at step 10"));
  EXPECT_THAT(ok.message(), HasSubstr("q[2] = nan"));
  EXPECT_FALSE(w->Step(1).ok());  // a faulted world refuses to go on
  w->StopRecording();
  auto rec = LoadRecording(path);
  ASSERT_TRUE(rec.ok());
  EXPECT_EQ(rec.value().time.size(), 11u);  // t = 0 and the 10 good steps
  EXPECT_FALSE(rec.value().truncated);
}

TEST(World, RestoringAfterAFaultStepsCleanly) {
  WorldSettings s;
  s.dt = 0.01;
  auto w = MakeWorld(s);
  (void)w->Add("choreo_test.faulty.nan", "bad", {{"nan_after", 0.1}}, {});
  ASSERT_TRUE(w->Prepare().ok());
  const std::string start = w->Snapshot();
  ASSERT_FALSE(w->Step(20).ok());
  ASSERT_TRUE(w->Restore(start).ok());
  // the fault and its per-step record are gone: the steps before t = 0.1 are fine again
  EXPECT_TRUE(w->Step(5).ok());
  EXPECT_NEAR(w->time(), 0.05, 1e-12);
}

TEST(World, ThrowingCreateIsReportedAndNothingStaysCreated) {
  auto w = MakeWorld();
  (void)w->Add("choreo.particles.spring_chain", "fine", {}, {"s.py", 1});
  (void)w->Add("choreo_test.faulty.throwing", "angry", {}, {"s.py", 2});
  sdk::Status ok = w->Prepare();
  ASSERT_FALSE(ok.ok());
  EXPECT_THAT(ok.message(), HasSubstr("s.py:2: object 'angry'"));
  EXPECT_THAT(ok.message(), HasSubstr("create failed: deliberate failure in create"));
  EXPECT_EQ(w->ObjectAt(1), nullptr);
}

TEST(World, DroppedChainComesToRestOnTheGround) {
  auto w = MakeWorld();
  auto p = Chain(10, 200.0, 0.5);
  p["start"] = glm::dvec3(0, 0, 0.5);
  (void)w->Add("choreo.particles.spring_chain", "rope", p, {});
  ASSERT_TRUE(w->RunUntil(3.0).ok());
  const auto st = w->StateOf(1);
  for (int i = 0; i < 10; ++i) {
    EXPECT_GE(st.q[3 * i + 2], 0.0);  // the projection leaves nothing below the plane
    EXPECT_LT(st.q[3 * i + 2], 1e-9);
    EXPECT_LT(std::fabs(st.v[3 * i + 2]), 1e-6);
  }
}

TEST(World, CommandSlotsHaveOneWriterUnlessAdditive) {
  auto w = MakeWorld();
  (void)w->Add("choreo_test.world.cart", "cart", {}, {});
  (void)w->Add("choreo_test.world.pusher", "p1", {{"target", std::string("cart")}, {"force", 2.0}}, {});
  ASSERT_TRUE(w->Step(100).ok());
  // x = ½·F·t² for the discrete scheme up to O(h): F = 2 N on 1 kg over 0.1 s
  EXPECT_NEAR(w->StateOf(1).q[0], 0.5 * 2.0 * 0.1 * 0.1, 2e-3 * 0.1);
  auto w2 = MakeWorld();
  (void)w2->Add("choreo_test.world.cart", "cart", {}, {});
  (void)w2->Add("choreo_test.world.pusher", "p1", {{"target", std::string("cart")}}, {});
  (void)w2->Add("choreo_test.world.pusher", "p2", {{"target", std::string("cart")}}, {});
  sdk::Status ok = w2->Prepare();
  ASSERT_FALSE(ok.ok());
  EXPECT_THAT(ok.message(), HasSubstr("command slot 'force'"));
  EXPECT_THAT(ok.message(), HasSubstr("already written by 'p1'"));
}

TEST(World, LiveParametersChangeWhileRunningOthersDoNot) {
  auto w = MakeWorld();
  (void)w->Add("choreo.particles.spring_chain", "chain", Chain(4), {});
  ASSERT_TRUE(w->Step(1).ok());
  EXPECT_TRUE(w->SetParam(1, "stiffness", 50.0).ok());
  EXPECT_EQ(std::get<double>(w->GetParam(1, "stiffness").value()), 50.0);
  sdk::Status s = w->SetParam(1, "masses", int64_t{9});
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("'masses' is not live"));
  EXPECT_THAT(w->SetParam(1, "stiffness", -1.0).message(), HasSubstr("out of range"));
}

TEST(World, RecordsEveryProbeMarkedRecorded) {
  const std::string path = ::testing::TempDir() + "/chain.chrec";
  auto w = MakeWorld();
  (void)w->Add("choreo.particles.spring_chain", "chain", Chain(5), {});
  ASSERT_TRUE(w->Record(path, 10).ok());
  ASSERT_TRUE(w->Step(100).ok());
  w->StopRecording();
  auto rec = LoadRecording(path);
  ASSERT_TRUE(rec.ok());
  ASSERT_EQ(rec.value().time.size(), 11u);
  EXPECT_NEAR(rec.value().time.back(), 0.1, 1e-12);
  bool found = false;
  for (const auto& [name, fields] : rec.value().objects) {
    if (name != "chain") continue;
    for (const auto& [field, data] : fields) {
      if (field == "positions") {
        found = true;
        EXPECT_EQ(data.shape, (std::vector<int64_t>{5, 3}));
        // the last frame is the world's current state
        EXPECT_EQ(data.data[data.data.size() - 1], w->StateOf(1).q[14]);
      }
    }
  }
  EXPECT_TRUE(found);
}

TEST(World, RefusesBadSettings) {
  WorldSettings s;
  s.dt = -1;
  EXPECT_THAT(World::Create(s, &Registry()).status().message(), HasSubstr("dt = -1"));
  s.dt = 0.01;
  s.threads = 0;
  EXPECT_THAT(World::Create(s, &Registry()).status().message(), HasSubstr("threads = 0"));
}

// ---- step reports ----

// two stiff pinned chains swinging under gravity on implicit Euler with one Newton iteration
// (cannot reach 1e-12 m/s) and a soft one with the defaults, stepped with `threads` workers
std::unique_ptr<World> NewtonWorld(int threads) {
  WorldSettings s;
  s.ground = false;
  s.dt = 0.01;
  s.threads = threads;
  s.integrator = "choreo.integrators.implicit_euler";
  s.integrator_params = {{"newton_iterations", int64_t{1}}, {"tolerance", 1e-12}};
  auto w = MakeWorld(s);
  for (const char* name : {"a", "b"}) {
    auto params = Chain(20, 1e5);
    params["pinned"] = std::vector<double>{0.0};
    (void)w->Add("choreo.particles.spring_chain", name, params, {});
  }
  auto soft = Chain(5, 10.0);
  soft["start"] = glm::dvec3(0, 1, 1);
  (void)w->Add("choreo.particles.spring_chain", "soft", soft, {}, "choreo.integrators.implicit_euler",
               {{"tolerance", 1e-9}});
  EXPECT_TRUE(w->Prepare().ok());
  return w;
}

TEST(World, StepReportsCountNotConvergedStepsAndWarnOncePerSimulator) {
  auto w = NewtonWorld(1);
  ASSERT_TRUE(w->Step(30).ok());
  for (uint32_t i : {0u, 1u}) {
    const SimulatorReport r = w->StepReportOf(i).value();
    EXPECT_EQ(r.steps, 30);
    EXPECT_EQ(r.flags, sdk::StepReport::kNotConverged);
    EXPECT_EQ(r.not_converged_steps, 30);
    EXPECT_EQ(r.first_not_converged_step, 0);
    EXPECT_EQ(r.newton_iterations, 30);
    EXPECT_EQ(r.max_iterations, 1);
    EXPECT_EQ(r.tolerance, 1e-12);
    EXPECT_GT(r.max_residual, 1e-12);
  }
  const SimulatorReport soft = w->StepReportOf(2).value();
  EXPECT_EQ(soft.flags, 0u);
  EXPECT_EQ(soft.not_converged_steps, 0);
  EXPECT_EQ(soft.first_not_converged_step, -1);
  EXPECT_GE(soft.newton_iterations, 30);
  int lines = 0;
  for (const std::string& line : w->warnings()) {
    if (line.find("did not converge") == std::string::npos) continue;
    ++lines;
    EXPECT_THAT(line, HasSubstr("integrator choreo.integrators.implicit_euler did not converge at "
                                "step 0 (t = 0 s)"));
    EXPECT_THAT(line, HasSubstr("tolerance 1e-12"));
    EXPECT_THAT(line, HasSubstr("raise newton_iterations (now 1)"));
  }
  EXPECT_EQ(lines, 2) << "one line for 'a', one for 'b', none for 'soft'";
  EXPECT_THAT(w->warnings().front(), HasSubstr("simulator 'a' (choreo.particles.spring_chain"));
}

TEST(World, StepReportsDoNotDependOnTheThreadCount) {
  auto one = NewtonWorld(1), four = NewtonWorld(4);
  ASSERT_TRUE(one->Step(25).ok());
  ASSERT_TRUE(four->Step(25).ok());
  EXPECT_EQ(one->StateHash(), four->StateHash());
  for (uint32_t i = 0; i < 3; ++i) {
    const SimulatorReport a = one->StepReportOf(i).value(), b = four->StepReportOf(i).value();
    EXPECT_EQ(a.not_converged_steps, b.not_converged_steps);
    EXPECT_EQ(a.newton_iterations, b.newton_iterations);
    EXPECT_EQ(a.max_residual, b.max_residual);
  }
  EXPECT_EQ(one->warnings(), four->warnings()) << "same lines in the same (scene) order";
}

TEST(World, StepReportIsForSimulatorsOnly) {
  auto w = MakeWorld();
  (void)w->Add("choreo.particles.spring_chain", "chain", Chain(3), {});
  ASSERT_TRUE(w->Prepare().ok());
  auto ground = w->StepReportOf(0);
  ASSERT_FALSE(ground.ok());
  EXPECT_THAT(ground.status().message(), HasSubstr("is an environment; only simulators have one"));
  EXPECT_EQ(w->StepReportOf(1).value().steps, 0);
  EXPECT_FALSE(w->StepReportOf(7).ok());
}

}  // namespace
}  // namespace choreo::core
