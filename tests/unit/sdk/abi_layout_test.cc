// Pins the binary interface between host and plugins (after MuJoCo's header test): the size and
// field offsets of every struct that crosses the boundary, and the virtual-function order and
// count of every SDK interface. A change to any of them fails here until CHOREO_ABI_VERSION moves
// and the table for the new version is added below, with an [ABI] entry in docs/CHANGES.md.
//
// Virtual slots are read from pointers to member functions under the Itanium C++ ABI (GCC and
// Clang on Linux), where a pointer to a virtual member holds 1 + its byte offset in the vtable.
// The count of an interface's slots is the slot of a function that a derived class adds first.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstring>
#include <sstream>
#include <string>

#include "choreo/sdk/character_interface.h"
#include "choreo/sdk/controller.h"
#include "choreo/sdk/environment.h"
#include "choreo/sdk/force_source.h"
#include "choreo/sdk/integrator.h"
#include "choreo/sdk/motion_filter.h"
#include "choreo/sdk/plugin_abi.h"
#include "choreo/sdk/renderer.h"
#include "choreo/sdk/simulator.h"
#include "choreo/sdk/step_report.h"
#include "choreo/sdk/viewer.h"

namespace choreo::sdk {
namespace {

// the vtable slot of a virtual member function (Itanium ABI)
template <class M>
long Slot(M member) {
  struct Representation {
    uintptr_t ptr;
    ptrdiff_t adj;
  } r;
  static_assert(sizeof(M) == sizeof(Representation), "not the Itanium member-pointer layout");
  std::memcpy(&r, &member, sizeof(r));
  if ((r.ptr & 1) == 0) return -1;  // not virtual
  return static_cast<long>((r.ptr - 1) / sizeof(void*));
}

// derived classes whose first added virtual sits right after the interface's last slot, and which
// may name the interface's protected members
#define CHOREO_SLOT_COUNTER(Base)       \
  struct Base##Count : Base {           \
    virtual void ChoreoAbiSentinel() {} \
  };
CHOREO_SLOT_COUNTER(Object)
CHOREO_SLOT_COUNTER(Simulator)
CHOREO_SLOT_COUNTER(Integrator)
CHOREO_SLOT_COUNTER(Controller)
CHOREO_SLOT_COUNTER(Environment)
CHOREO_SLOT_COUNTER(MotionFilter)
CHOREO_SLOT_COUNTER(FilterContext)
CHOREO_SLOT_COUNTER(Renderer)
CHOREO_SLOT_COUNTER(Host)
CHOREO_SLOT_COUNTER(GeometryService)
CHOREO_SLOT_COUNTER(PrepareContext)
CHOREO_SLOT_COUNTER(WorldAccess)
CHOREO_SLOT_COUNTER(Ability)
CHOREO_SLOT_COUNTER(CharacterAbility)
CHOREO_SLOT_COUNTER(ForceSourceAbility)
CHOREO_SLOT_COUNTER(ViewerSession)
CHOREO_SLOT_COUNTER(InteractiveViewer)
CHOREO_SLOT_COUNTER(PickTarget)
#undef CHOREO_SLOT_COUNTER

// Object::FindAbility is protected: named through a derived class
struct ObjectAccessor : Object {
  static long FindAbilitySlot() { return Slot(&ObjectAccessor::FindAbility); }
};

// the layout as text, one "what value" per line
std::string ActualLayout() {
  std::ostringstream out;
#define SIZE(T) out << "sizeof " #T " " << sizeof(T) << "\n"
#define FIELD(T, f) out << "offset " #T "." #f " " << offsetof(T, f) << "\n"
#define VSLOT(T, f) out << "slot " #T "::" #f " " << Slot(&T::f) << "\n"
#define VCOUNT(T) out << "slots " #T " " << Slot(&T##Count::ChoreoAbiSentinel) << "\n"
  // ---- the C ABI ----
  SIZE(ChoreoParamSpec);
  FIELD(ChoreoParamSpec, name);
  FIELD(ChoreoParamSpec, type);
  FIELD(ChoreoParamSpec, unit);
  FIELD(ChoreoParamSpec, min);
  FIELD(ChoreoParamSpec, max);
  FIELD(ChoreoParamSpec, default_number);
  FIELD(ChoreoParamSpec, default_text);
  FIELD(ChoreoParamSpec, choices);
  FIELD(ChoreoParamSpec, doc);
  FIELD(ChoreoParamSpec, flags);
  FIELD(ChoreoParamSpec, children);
  FIELD(ChoreoParamSpec, child_count);
  FIELD(ChoreoParamSpec, rows);
  FIELD(ChoreoParamSpec, cols);
  SIZE(ChoreoExtent);
  FIELD(ChoreoExtent, min);
  FIELD(ChoreoExtent, max);
  SIZE(ChoreoStatus);
  FIELD(ChoreoStatus, code);
  FIELD(ChoreoStatus, message);
  SIZE(ChoreoCreateArgs);
  FIELD(ChoreoCreateArgs, struct_size);
  FIELD(ChoreoCreateArgs, params);
  FIELD(ChoreoCreateArgs, host);
  FIELD(ChoreoCreateArgs, object_name);
  SIZE(ChoreoFactory);
  FIELD(ChoreoFactory, name);
  FIELD(ChoreoFactory, kind);
  FIELD(ChoreoFactory, params);
  FIELD(ChoreoFactory, param_count);
  FIELD(ChoreoFactory, summary);
  FIELD(ChoreoFactory, example_params);
  FIELD(ChoreoFactory, example_objects);
  FIELD(ChoreoFactory, create);
  FIELD(ChoreoFactory, destroy);
  SIZE(ChoreoPluginDescriptor);
  FIELD(ChoreoPluginDescriptor, abi_version);
  FIELD(ChoreoPluginDescriptor, struct_size);
  FIELD(ChoreoPluginDescriptor, build_tag);
  FIELD(ChoreoPluginDescriptor, name);
  FIELD(ChoreoPluginDescriptor, version);
  FIELD(ChoreoPluginDescriptor, factories);
  FIELD(ChoreoPluginDescriptor, factory_count);
  // ---- C++ structs passed across (standard-layout ones with offsets) ----
  SIZE(StepContext);
  FIELD(StepContext, time);
  FIELD(StepContext, dt);
  FIELD(StepContext, step);
  FIELD(StepContext, gravity);
  FIELD(StepContext, host);
  FIELD(StepContext, world);
  FIELD(StepContext, report);
  SIZE(StepReport);
  FIELD(StepReport, flags);
  FIELD(StepReport, newton_iterations);
  FIELD(StepReport, max_residual);
  FIELD(StepReport, tolerance);
  FIELD(StepReport, max_iterations);
  SIZE(StateLayout);
  FIELD(StateLayout, nq);
  FIELD(StateLayout, nv);
  FIELD(StateLayout, naux);
  SIZE(StateView);
  SIZE(ConstStateView);
  SIZE(CommandBinding);
  FIELD(CommandBinding, slot);
  FIELD(CommandBinding, size);
  SIZE(BoundCommand);
  SIZE(CommandView);
  SIZE(CommandSlot);
  SIZE(ObjectRef);
  SIZE(Value);
  SIZE(Params);
  SIZE(ProbeValue);
  SIZE(Probe);
  SIZE(Action);
  SIZE(Interface);
  SIZE(SparseTriplets);
  SIZE(Status);
  SIZE(DrawList);
  SIZE(Camera);
  SIZE(Image);
  SIZE(Shape);
  SIZE(PickRay);
  SIZE(PickEvent);
  FIELD(PickEvent, kind);
  FIELD(PickEvent, ray);
  SIZE(ViewerOptions);
  SIZE(CharacterModel);
  SIZE(Motion);
  SIZE(MotionAnnotation);
  SIZE(FilterReport);
  SIZE(FilterArray);
  // ---- virtual-function order of every interface ----
  VSLOT(Object, Layout);
  VSLOT(Object, InitState);
  VSLOT(Object, Prepare);
  VSLOT(Object, OnRestore);
  VSLOT(Object, DescribeInterface);
  VSLOT(Object, SetLiveParam);
  VSLOT(Object, Draw);
  out << "slot Object::FindAbility " << ObjectAccessor::FindAbilitySlot() << "\n";
  VCOUNT(Object);
  VSLOT(Simulator, CommandSlots);
  VSLOT(Simulator, Accelerations);
  VSLOT(Simulator, Integrate);
  VSLOT(Simulator, Jacobian);
  VSLOT(Simulator, FilterVelocity);
  VSLOT(Simulator, Project);
  VSLOT(Simulator, NeedsStateBeforeStep);
  VSLOT(Simulator, SelfIntegrating);
  VSLOT(Simulator, Step);
  VSLOT(Simulator, Positions);
  VSLOT(Simulator, CenterOfMass);
  VCOUNT(Simulator);
  VSLOT(Integrator, Order);
  VSLOT(Integrator, Symplectic);
  VSLOT(Integrator, Advance);
  VCOUNT(Integrator);
  VSLOT(Controller, Compute);
  VCOUNT(Controller);
  VSLOT(Environment, ApplyEdits);
  VCOUNT(Environment);
  VSLOT(MotionFilter, Apply);
  VCOUNT(MotionFilter);
  VSLOT(FilterContext, Progress);
  VSLOT(FilterContext, Cancelled);
  VCOUNT(FilterContext);
  VSLOT(Renderer, Render);
  VCOUNT(Renderer);
  VSLOT(Host, Log);
  VSLOT(Host, Geometry);
  VSLOT(Host, Seed);
  VSLOT(Host, Name);
  VSLOT(Host, Lookup);
  VSLOT(Host, Gravity);
  VSLOT(Host, TimeStep);
  VSLOT(Host, ImportCharacter);
  VCOUNT(Host);
  VSLOT(GeometryService, Add);
  VSLOT(GeometryService, Move);
  VSLOT(GeometryService, Remove);
  VSLOT(GeometryService, Get);
  VSLOT(GeometryService, Version);
  VSLOT(GeometryService, ForEach);
  VSLOT(GeometryService, RayCast);
  VSLOT(GeometryService, Closest);
  VSLOT(GeometryService, OverlapSphere);
  VCOUNT(GeometryService);
  VSLOT(PrepareContext, BindCommand);
  VSLOT(PrepareContext, SimulatorOf);
  VSLOT(PrepareContext, IndexOf);
  VCOUNT(PrepareContext);
  VSLOT(WorldAccess, StateOf);
  VCOUNT(WorldAccess);
  VCOUNT(Ability);
  VSLOT(CharacterAbility, Model);
  VCOUNT(CharacterAbility);
  VSLOT(ForceSourceAbility, ForceTarget);
  VSLOT(ForceSourceAbility, ForcesAt);
  VSLOT(ForceSourceAbility, Applied);
  VCOUNT(ForceSourceAbility);
  SIZE(ForceQuery);
  FIELD(ForceQuery, time);
  FIELD(ForceQuery, q);
  FIELD(ForceQuery, v);
  FIELD(ForceQuery, current);
  FIELD(ForceQuery, own);
  SIZE(ForceReport);
  FIELD(ForceReport, forces);
  FIELD(ForceReport, generalized);
  VSLOT(ViewerSession, Time);
  VSLOT(ViewerSession, TimeStep);
  VSLOT(ViewerSession, Step);
  VSLOT(ViewerSession, FrameCount);
  VSLOT(ViewerSession, CurrentFrame);
  VSLOT(ViewerSession, SeekFrame);
  VSLOT(ViewerSession, BuildDrawList);
  VSLOT(ViewerSession, SceneCamera);
  VSLOT(ViewerSession, Objects);
  VSLOT(ViewerSession, GetParam);
  VSLOT(ViewerSession, SetParam);
  VSLOT(ViewerSession, ReadProbe);
  VSLOT(ViewerSession, Pick);
  VSLOT(ViewerSession, StatusLine);
  VCOUNT(ViewerSession);
  VSLOT(InteractiveViewer, Run);
  VCOUNT(InteractiveViewer);
  VSLOT(PickTarget, OnPick);
  VSLOT(PickTarget, OnPickEvent);
  VCOUNT(PickTarget);
#undef SIZE
#undef FIELD
#undef VSLOT
#undef VCOUNT
  return out.str();
}

// The pinned layout of each released ABI version (64-bit Linux, libstdc++ with the C++11 ABI,
// asserts on or off alike). Generated by this test's failure message; paste it in only together
// with a version bump.
const char* ExpectedLayout(unsigned version) {
  switch (version) {
    case 2:
      return
#include "abi_layout_v2.inc"
          ;
    case 3:
      return
#include "abi_layout_v3.inc"
          ;
    case 4:
      return
#include "abi_layout_v4.inc"
          ;
    case 5:
      return
#include "abi_layout_v5.inc"
          ;
    default:
      return nullptr;
  }
}

TEST(AbiLayout, MatchesThePinnedTableOfThisVersion) {
  const std::string actual = ActualLayout();
  const char* expected = ExpectedLayout(CHOREO_ABI_VERSION);
  ASSERT_NE(expected, nullptr)
      << "no pinned layout for CHOREO_ABI_VERSION " << CHOREO_ABI_VERSION
      << ": add tests/unit/sdk/abi_layout_v" << CHOREO_ABI_VERSION
      << ".inc holding this table (one C string literal per line) and a case for it:\n"
      << actual;
  EXPECT_EQ(actual, expected)
      << "the binary interface changed without a version bump. Bump CHOREO_ABI_VERSION in "
         "sdk/include/choreo/sdk/plugin_abi.h, pin the new table in tests/unit/sdk/abi_layout_v<N>"
         ".inc, and say what changed under [ABI] in docs/CHANGES.md. The layout now:\n"
      << actual;
}

TEST(AbiLayout, SlotsAreReadFromTheVtable) {
  // the reader itself: a derived class's first new virtual follows its base's last one
  struct Base {
    virtual ~Base() = default;
    virtual void A() {}
    virtual void B() {}
  };
  struct Derived : Base {
    virtual void C() {}
  };
  EXPECT_EQ(Slot(&Base::A), 2);  // the destructor takes two slots (complete, deleting)
  EXPECT_EQ(Slot(&Base::B), 3);
  EXPECT_EQ(Slot(&Derived::C), 4);
}

}  // namespace
}  // namespace choreo::sdk
