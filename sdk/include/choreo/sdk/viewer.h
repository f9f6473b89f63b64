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

/// What a pick event reports. The viewer's pick gesture (the left button, outside the panels)
/// offers a press the moment the button goes down; an object that takes it owns the drag, and the
/// moves and the release that follow go to it alone. When no object takes the press the camera
/// orbits as before, and a release that did not move the pointer is offered as a click.
enum class PickKind : int32_t {
  kClick = 0,    ///< a press and release without a drag that no object took as a press
  kPress = 1,    ///< the button went down: taking it starts a drag
  kMove = 2,     ///< the pointer moved during a drag (the owner only)
  kRelease = 3,  ///< the button came up: the drag ends (the owner only)
};

/// One pick event: what happened and the ray through the pointer at that moment.
struct PickEvent {
  PickKind kind = PickKind::kClick;
  PickRay ray;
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
  /// Routes a pick event to the world's objects that have the PickTarget ability, of any kind
  /// (simulator, controller, environment), in scene order. A click or a press is offered to each
  /// until one takes it; the object that takes a press owns the drag, so the moves and the
  /// release that follow go to it alone (and nobody else sees them), and the release ends the
  /// drag. Returns true when an object took the event (for a move or a release: when a drag is
  /// under way). The status line names the object. Edits that objects queue land at the next step.
  virtual bool Pick(const PickEvent& event) = 0;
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

/// The ability of an object that takes mouse picks and drags (a terrain that places cubes on a
/// click, the path editor that drags control points). Override OnPick for clicks only, or
/// OnPickEvent for drags. Called from the viewer's thread between steps, never during one.
class CHOREO_SDK_API PickTarget : public Ability {
 public:
  static constexpr const char* kAbilityId = "choreo.ability.pick_target";
  virtual ~PickTarget();
  /// A click: returns true when it was used. Edits to the world state are queued and applied at
  /// the next step (an environment's ApplyEdits). Default: not used.
  virtual bool OnPick(const PickRay& ray) {
    (void)ray;
    return false;
  }
  /// Any pick event. Return true from a press to own the drag: the moves and the release then
  /// come here alone (their return value only reports whether they were used). Default: a click
  /// goes to OnPick and every other event is declined, so a click-only target never holds a drag
  /// and a drag that starts over it still orbits the camera.
  virtual bool OnPickEvent(const PickEvent& event) {
    return event.kind == PickKind::kClick && OnPick(event.ray);
  }
};

}  // namespace choreo::sdk
