// Interactive viewing: the host app runs a world and offers it to a viewer plugin through a
// ViewerSession; the viewer (a RENDERER that has the InteractiveViewer ability) owns the window,
// the input and the panels. Neither side knows the other's types.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "choreo/sdk/draw_list.h"
#include "choreo/sdk/export.h"
#include "choreo/sdk/params.h"
#include "choreo/sdk/renderer.h"
#include "choreo/sdk/status.h"

namespace choreo::sdk {

/// One object of the viewed world, for the viewer's panels.
struct ViewedObject {
  std::string name;
  std::string type_id;
  std::string kind;                  ///< "simulator", "controller", "environment"
  std::vector<ParamSpec> schema;     ///< its factory's parameters (LIVE ones may be edited)
  std::vector<std::string> probes;   ///< probe names, for read-outs
};

/// A mouse pick: a ray from the camera through the cursor, in world coordinates.
struct PickRay {
  glm::dvec3 origin{0.0};
  glm::dvec3 direction{0.0, 0.0, -1.0};  ///< unit
  int button = 0;                        ///< 0 left, 1 right, 2 middle
  bool shift = false;
};

/// The world as the host app offers it to a viewer. Called from the viewer's thread only.
class CHOREO_SDK_API ViewerSession {
 public:
  virtual ~ViewerSession();
  /// Simulated time of the frame shown, s, and the world's time step.
  virtual double Time() const = 0;
  virtual double TimeStep() const = 0;
  /// Advances the world by `steps` steps from the newest frame (scrubbing back and then
  /// stepping first returns to the newest frame). Each step's state is kept in the history.
  virtual Status Step(int steps) = 0;
  /// Frames kept so far (frame 0 is the initial state) and the one shown.
  virtual int FrameCount() const = 0;
  virtual int CurrentFrame() const = 0;
  /// Shows an earlier (or the newest) frame, restored exactly from the history.
  virtual Status SeekFrame(int frame) = 0;
  /// The frame's draw list and a camera framed to fit it (or the scene's chosen camera).
  virtual void BuildDrawList(DrawList& out) = 0;
  virtual Camera SceneCamera() = 0;
  /// The objects, their parameters and probes.
  virtual std::vector<ViewedObject> Objects() = 0;
  virtual Result<Value> GetParam(const std::string& object, const std::string& name) = 0;
  /// Sets a LIVE parameter (validated by the kernel; the error says why a value is refused).
  virtual Status SetParam(const std::string& object, const std::string& name, const Value& value) = 0;
  /// Reads a probe of an object as flat reals.
  virtual Result<std::vector<double>> ReadProbe(const std::string& object, const std::string& probe) = 0;
  /// Offers a pick to every environment that accepts picks (the first that takes it wins); true
  /// when one took it. Edits it makes land at the next step.
  virtual bool Pick(const PickRay& ray) = 0;
  /// A line for the viewer's status bar (the last warning or error), "" when none.
  virtual std::string StatusLine() const = 0;
};

/// What `choreo view` asks of the viewer.
struct ViewerOptions {
  int width = 1280;
  int height = 720;
  std::string title = "choreo view";
  std::string screenshot_path = "choreo_screenshot.png";  ///< where the screenshot key writes
  /// Close after this many drawn frames (0: run until the window closes). For tests.
  int max_frames = 0;
};

/// The ability of a renderer that can run an interactive window (Object::As<InteractiveViewer>).
class CHOREO_SDK_API InteractiveViewer : public Ability {
 public:
  static constexpr const char* kAbilityId = "choreo.ability.interactive_viewer";
  virtual ~InteractiveViewer();
  /// Opens the window and runs until it closes. An error says why no window could open (no
  /// display, no OpenGL 3.3), so the host can suggest `choreo run --render`.
  virtual Status Run(ViewerSession& session, const ViewerOptions& options) = 0;
};

/// The ability of an environment that takes mouse picks (the quadruped's terrain places cubes).
class CHOREO_SDK_API PickTarget : public Ability {
 public:
  static constexpr const char* kAbilityId = "choreo.ability.pick_target";
  virtual ~PickTarget();
  /// Returns true when the pick was used; edits are queued and applied in ApplyEdits.
  virtual bool OnPick(const PickRay& ray) = 0;
};

}  // namespace choreo::sdk
