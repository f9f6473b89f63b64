// The OpenGL viewer (see viewer.h).
#include "viewer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "gl_api.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_stdlib.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <glm/geometric.hpp>

#include "offscreen.h"
#include "orbit_camera.h"
#include "png_file.h"

namespace choreo::render_gl {

namespace {

// ---- GLFW errors ----

// GLFW reports errors through one process-wide callback; the last one explains a failed call
std::string& LastGlfwError() {
  static std::string error;
  return error;
}

void RememberGlfwError(int code, const char* description) {
  LastGlfwError() = description ? description : "GLFW error " + std::to_string(code);
}

std::string GlfwWhy() {
  return LastGlfwError().empty() ? std::string("no reason given") : LastGlfwError();
}

// ---- small helpers ----

constexpr double kClickSlop = 3.0;  // px a press may move and still count as a click
constexpr double kHugeBound = 1e300;

// the non-empty pieces of `text` between separators
std::vector<std::string> SplitList(const char* text, char separator) {
  std::vector<std::string> out;
  std::string current;
  for (const char* p = text ? text : "";; ++p) {
    if (*p == separator || *p == '\0') {
      if (!current.empty()) out.push_back(current);
      current.clear();
      if (*p == '\0') break;
    } else {
      current += *p;
    }
  }
  return out;
}

std::vector<std::string> SplitChoices(const char* choices) { return SplitList(choices, '|'); }

// a label with its unit, unless the unit is empty or dimensionless
std::string LabelOf(const sdk::ParamSpec& spec) {
  std::string label = spec.name;
  if (spec.unit && *spec.unit && std::string_view(spec.unit) != "1") {
    label += std::string(" [") + spec.unit + "]";
  }
  return label;
}

// the hover text of a parameter: its doc, its bounds and whether it may change while running (a
// field of a record takes the LIVE flag of its list, not its own)
std::string TooltipOf(const sdk::ParamSpec& spec, bool field_of_live_list = false) {
  std::string tip = spec.doc ? spec.doc : "";
  const bool numeric = spec.type == CHOREO_PARAM_REAL || spec.type == CHOREO_PARAM_INT ||
                       spec.type == CHOREO_PARAM_VEC2 || spec.type == CHOREO_PARAM_VEC3 ||
                       spec.type == CHOREO_PARAM_REAL_LIST || spec.type == CHOREO_PARAM_VEC3_LIST;
  if (numeric && (spec.min > -kHugeBound || spec.max < kHugeBound)) {
    char range[96];
    std::snprintf(range, sizeof(range), "\nrange [%g, %g]", spec.min, spec.max);
    tip += range;
  }
  if (spec.unit && *spec.unit) tip += std::string("\nunit: ") + spec.unit;
  if (field_of_live_list) {
    tip += "\nLIVE: a change sets the whole list again";
  } else {
    tip += (spec.flags & CHOREO_PARAM_LIVE) ? "\nLIVE: may change while running"
                                            : "\nfixed once the scene is built";
  }
  return tip;
}

// the pair of bounds ImGui clamps drags to; ImGui needs both ends finite
struct Bounds {
  double lo, hi;
};

Bounds DragBounds(const sdk::ParamSpec& spec) {
  return {std::max(spec.min, -kHugeBound), std::min(spec.max, kHugeBound)};
}

// a drag speed that moves a value by about half a percent per pixel
float DragSpeed(double magnitude) {
  return static_cast<float>(std::max(0.005 * std::fabs(magnitude), 1e-4));
}

ImU32 ToImColor(const sdk::Color& c) {
  auto byte = [](double v) {
    return static_cast<int>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
  };
  return IM_COL32(byte(LinearToSrgb(c.r)), byte(LinearToSrgb(c.g)), byte(LinearToSrgb(c.b)),
                  byte(c.a));
}

const ImVec4 kErrorColor(1.0f, 0.45f, 0.4f, 1.0f);

// ---- parameter widgets ----

constexpr size_t kInlineListElements = 8;  // longer REAL_LISTs fold into a list of fields

// a new record: a copy of the last one, or an empty one that the kernel fills with the defaults
void AddRecord(sdk::RecordList& list) {
  list.push_back(list.empty() ? sdk::Record{} : list.back());
}

// the label of a record's tree node: its index and its first two scalar fields ("[1] time=2
// duration=0.5"), so folded records can still be told apart
std::string RecordLabel(const sdk::ParamSpec& spec, const sdk::Record& record, size_t index) {
  std::string label = "[" + std::to_string(index) + "]";
  int shown = 0;
  for (uint32_t c = 0; c < spec.child_count && shown < 2; ++c) {
    const sdk::ParamSpec& field = spec.children[c];
    const bool scalar = field.type == CHOREO_PARAM_REAL || field.type == CHOREO_PARAM_INT ||
                        field.type == CHOREO_PARAM_BOOL || field.type == CHOREO_PARAM_ENUM;
    auto it = record.fields.find(field.name);
    if (!scalar || it == record.fields.end()) continue;
    label += std::string(" ") + field.name + "=" + sdk::FormatValue(it->second);
    ++shown;
  }
  return label;
}

// Widgets for parameter values, one per type, shared by the top-level rows and the fields of
// records. Edit() draws the widget of `value` (text where its type has none), changes `value` in
// place and returns true when the user changed it this frame; the caller sends the whole value to
// the kernel, which validates it, so the widgets only keep drags inside the spec's bounds.
class ValueWidgets {
 public:
  // opens the record-list trees drawn until the next call (once: the user may fold them again)
  void set_expand(bool expand) { expand_ = expand; }

  bool Edit(const std::string& label, const sdk::ParamSpec& spec, sdk::Value& value) {
    const Bounds b = DragBounds(spec);
    bool changed = false;
    if (spec.type == CHOREO_PARAM_REAL && std::holds_alternative<double>(value)) {
      double& x = std::get<double>(value);
      changed = ImGui::DragScalar(label.c_str(), ImGuiDataType_Double, &x, DragSpeed(x), &b.lo,
                                  &b.hi, "%.6g");
    } else if (spec.type == CHOREO_PARAM_INT && std::holds_alternative<int64_t>(value)) {
      int64_t& x = std::get<int64_t>(value);
      const int64_t lo = static_cast<int64_t>(std::max(b.lo, -9.2e18));
      const int64_t hi = static_cast<int64_t>(std::min(b.hi, 9.2e18));
      changed = ImGui::DragScalar(label.c_str(), ImGuiDataType_S64, &x, 0.2f, &lo, &hi, "%lld");
    } else if (spec.type == CHOREO_PARAM_BOOL && std::holds_alternative<bool>(value)) {
      changed = ImGui::Checkbox(label.c_str(), &std::get<bool>(value));
    } else if (spec.type == CHOREO_PARAM_STRING && std::holds_alternative<std::string>(value)) {
      changed = EditString(label, std::get<std::string>(value));
    } else if (spec.type == CHOREO_PARAM_ENUM && std::holds_alternative<std::string>(value)) {
      std::string& current = std::get<std::string>(value);
      if (ImGui::BeginCombo(label.c_str(), current.c_str())) {
        for (const std::string& choice : SplitChoices(spec.choices)) {
          if (ImGui::Selectable(choice.c_str(), choice == current) && choice != current) {
            current = choice;
            changed = true;
          }
        }
        ImGui::EndCombo();
      }
    } else if (spec.type == CHOREO_PARAM_VEC2 && std::holds_alternative<glm::dvec2>(value)) {
      glm::dvec2& x = std::get<glm::dvec2>(value);
      changed = ImGui::DragScalarN(label.c_str(), ImGuiDataType_Double, &x.x, 2,
                                   DragSpeed(glm::length(x)), &b.lo, &b.hi, "%.4g");
    } else if (spec.type == CHOREO_PARAM_VEC3 && std::holds_alternative<glm::dvec3>(value)) {
      glm::dvec3& x = std::get<glm::dvec3>(value);
      changed = ImGui::DragScalarN(label.c_str(), ImGuiDataType_Double, &x.x, 3,
                                   DragSpeed(glm::length(x)), &b.lo, &b.hi, "%.4g");
    } else if (spec.type == CHOREO_PARAM_REAL_LIST &&
               std::holds_alternative<std::vector<double>>(value)) {
      return EditRealList(label, spec, std::get<std::vector<double>>(value));
    } else if (spec.type == CHOREO_PARAM_RECORD_LIST &&
               std::holds_alternative<sdk::RecordList>(value)) {
      return EditRecordList(label, spec, std::get<sdk::RecordList>(value));
    } else {
      ImGui::TextDisabled("%s = %s", label.c_str(), sdk::FormatValue(value).c_str());
    }
    Hint(spec);
    return changed;
  }

 private:
  void Hint(const sdk::ParamSpec& spec) const {
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", TooltipOf(spec, record_depth_ > 0).c_str());
  }

  // typing edits a copy kept across frames; the value changes once, on Enter or when the field
  // loses focus, so the kernel is not asked to take every prefix of a word
  bool EditString(const std::string& label, std::string& value) {
    const ImGuiID id = ImGui::GetID(label.c_str());
    auto [it, inserted] = text_.try_emplace(id, value);
    std::string& typed = it->second;
    ImGui::InputText(label.c_str(), &typed);
    if (ImGui::IsItemDeactivatedAfterEdit() && typed != value) {
      value = typed;
      return true;
    }
    // not being typed in: follow the value (a refusal, a seek or a record removed above)
    if (!ImGui::IsItemActive()) typed = value;
    return false;
  }

  bool EditRealList(const std::string& label, const sdk::ParamSpec& spec,
                    std::vector<double>& list) {
    const Bounds b = DragBounds(spec);
    double magnitude = 0.0;
    for (double x : list) magnitude = std::max(magnitude, std::fabs(x));
    if (list.empty()) {
      ImGui::TextDisabled("%s = []", label.c_str());
      Hint(spec);
      return false;
    }
    if (list.size() <= kInlineListElements) {
      const bool changed = ImGui::DragScalarN(label.c_str(), ImGuiDataType_Double, list.data(),
                                              static_cast<int>(list.size()), DragSpeed(magnitude),
                                              &b.lo, &b.hi, "%.4g");
      Hint(spec);
      return changed;
    }
    const std::string head = label + "  (" + std::to_string(list.size()) + " values)";
    const bool open = ImGui::TreeNode(label.c_str(), "%s", head.c_str());
    Hint(spec);
    if (!open) return false;
    bool changed = false;
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string element = "[" + std::to_string(i) + "]";
      changed |= ImGui::DragScalar(element.c_str(), ImGuiDataType_Double, &list[i],
                                   DragSpeed(magnitude), &b.lo, &b.hi, "%.6g");
    }
    ImGui::TreePop();
    return changed;
  }

  // a tree node per record, its fields drawn by Edit(); "remove" and "add record" change the
  // list's length
  bool EditRecordList(const std::string& label, const sdk::ParamSpec& spec, sdk::RecordList& list) {
    const std::string head =
        label + "  (" + std::to_string(list.size()) + (list.size() == 1 ? " record)" : " records)");
    if (expand_) ImGui::SetNextItemOpen(true, ImGuiCond_Once);
    const bool open = ImGui::TreeNode(label.c_str(), "%s", head.c_str());
    Hint(spec);
    if (!open) return false;
    bool changed = false;
    std::optional<size_t> removed;
    ++record_depth_;
    for (size_t i = 0; i < list.size(); ++i) {
      ImGui::PushID(static_cast<int>(i));
      if (expand_) ImGui::SetNextItemOpen(true, ImGuiCond_Once);
      if (ImGui::TreeNode("record", "%s", RecordLabel(spec, list[i], i).c_str())) {
        for (uint32_t c = 0; c < spec.child_count; ++c) {
          const sdk::ParamSpec& field = spec.children[c];
          auto it = list[i].fields.find(field.name);
          if (it == list[i].fields.end()) continue;  // validated records hold every field
          ImGui::PushID(field.name);
          changed |= Edit(LabelOf(field), field, it->second);
          ImGui::PopID();
        }
        if (ImGui::SmallButton("remove")) removed = i;
        ImGui::TreePop();
      }
      ImGui::PopID();
    }
    --record_depth_;
    if (removed) {
      list.erase(list.begin() + static_cast<std::ptrdiff_t>(*removed));
      changed = true;
    }
    if (ImGui::SmallButton("add record")) {
      AddRecord(list);
      changed = true;
    }
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip(list.empty() ? "a record with the defaults" : "a copy of the last record");
    }
    ImGui::TreePop();
    return changed;
  }

  bool expand_ = false;
  int record_depth_ = 0;
  std::map<ImGuiID, std::string> text_;  // what is typed in each STRING field, by widget id
};

// one edit of CHOREO_VIEWER_EDITS: OBJECT.PARAM[INDEX].FIELD followed by '=' NUMBER, '+' or '-'
struct ScriptedEdit {
  std::string object, param, field;
  std::optional<size_t> index;
  char op = '=';
  double number = 0.0;
};

// ---- the window ----

// One run of the interactive window: the session, the camera, playback state, input and panels.
class ViewerWindow {
 public:
  ViewerWindow(sdk::ViewerSession& session, const sdk::ViewerOptions& options,
               const ViewerSettings& settings, GLFWwindow* window, GlScene& scene, std::string note)
      : session_(session),
        options_(options),
        window_(window),
        scene_(scene),
        camera_(session.SceneCamera()),
        playing_(settings.autoplay),
        speed_(settings.steps_per_frame),
        objects_(session.Objects()),
        message_(std::move(note)) {
    // the first simulator with a centre of mass is the one the test log follows
    for (const sdk::ViewedObject& o : objects_) {
      if (o.kind == "simulator" &&
          std::find(o.probes.begin(), o.probes.end(), "center_of_mass") != o.probes.end()) {
        com_object_ = o.name;
        break;
      }
    }
    if (const char* path = std::getenv("CHOREO_VIEWER_LOG"); path && *path) {
      log_ = std::fopen(path, "a");
      if (!log_) {
        std::fprintf(stderr, "choreo view: cannot append to CHOREO_VIEWER_LOG '%s'\n", path);
      }
    }
    // trees to open and edits to make, for tests and pictures, separated by ';'
    for (const std::string& key : SplitList(std::getenv("CHOREO_VIEWER_EXPAND"), ';')) {
      expand_.insert(key);
    }
    edits_ = SplitList(std::getenv("CHOREO_VIEWER_EDITS"), ';');
    logged_probes_ = SplitList(std::getenv("CHOREO_VIEWER_PROBES"), ';');
    glfwGetCursorPos(window_, &last_x_, &last_y_);
    glfwSetWindowUserPointer(window_, this);
    InstallCallbacks();
  }

  ~ViewerWindow() {
    if (log_) std::fclose(log_);
    glfwSetWindowUserPointer(window_, nullptr);
  }

  sdk::Status Loop();

 private:
  static ViewerWindow& From(GLFWwindow* w) {
    return *static_cast<ViewerWindow*>(glfwGetWindowUserPointer(w));
  }
  void InstallCallbacks();
  void OnKey(int key, int action, int mods);
  void OnMouseButton(int button, int action, int mods);
  void OnCursor(double x, double y);
  void OnScroll(double dy);
  bool SendPick(sdk::PickKind kind);

  void TogglePlay() { playing_ = !playing_; }
  void StepOnce();
  void Fault(const sdk::Status& why);
  void Seek(int frame);
  void PlaybackPanel(const DrawCounts& counts);
  void ObjectsPanel();
  void ObjectSection(const sdk::ViewedObject& o);
  void ParamRow(const sdk::ViewedObject& o, const sdk::ParamSpec& spec);
  sdk::Status CommitParam(const std::string& object, const sdk::ParamSpec& spec,
                          const sdk::Value& value);
  sdk::Status ApplyScriptedEdit(const std::string& text, const ScriptedEdit& edit);
  void ApplyNextScriptedEdit();
  void Labels(const sdk::DrawList& draw, const sdk::Camera& camera);
  void Screenshot(int width, int height);
  std::optional<glm::dvec3> CenterOfMass(const std::string& object);
  std::string ProbeFields();
  void LogFrame(int current, int count, double time, double frame_ms, double step_ms,
                const std::optional<glm::dvec3>& com, const std::string& probes, bool was_playing);

  sdk::ViewerSession& session_;
  const sdk::ViewerOptions& options_;
  GLFWwindow* window_;
  GlScene& scene_;
  OrbitCamera camera_;
  bool playing_;
  int speed_;
  std::vector<sdk::ViewedObject> objects_;
  std::string com_object_;
  std::map<std::string, std::string> refusals_;  // "object.param" → the kernel's refusal
  std::string error_;                            // why playback stopped
  std::string message_;                          // the last action's outcome (screenshot, pick)
  bool screenshot_requested_ = false;
  // the cursor, and a drag: the button that started it outside the panels, how far it went
  double last_x_ = 0.0, last_y_ = 0.0;
  int drag_button_ = -1;
  double drag_distance_ = 0.0;
  bool shift_ = false;
  bool drag_taken_ = false;  // an object took the left press: the drag is its, not the camera's
  int frames_drawn_ = 0;
  int picks_ = 0;        // clicks offered to the world, for the log
  int drag_events_ = 0;  // presses, moves and releases an object took, for the log
  double frame_ms_ = 0.0;
  std::FILE* log_ = nullptr;
  sdk::DrawList draw_;
  ValueWidgets widgets_;
  // for tests and pictures: "object.param" trees opened at the start (CHOREO_VIEWER_EXPAND), and
  // edits applied one per frame through the widgets' code (CHOREO_VIEWER_EDITS)
  std::set<std::string> expand_;
  std::vector<std::string> edits_;
  size_t next_edit_ = 0;
  // "object.probe" read-outs written to the log each frame (CHOREO_VIEWER_PROBES)
  std::vector<std::string> logged_probes_;
};

void ViewerWindow::InstallCallbacks() {
  // ImGui's back end sees every event first; it was initialised without callbacks of its own
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int scancode, int action, int mods) {
    ImGui_ImplGlfw_KeyCallback(w, key, scancode, action, mods);
    From(w).OnKey(key, action, mods);
  });
  glfwSetCharCallback(window_,
                      [](GLFWwindow* w, unsigned int c) { ImGui_ImplGlfw_CharCallback(w, c); });
  glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int mods) {
    ImGui_ImplGlfw_MouseButtonCallback(w, button, action, mods);
    From(w).OnMouseButton(button, action, mods);
  });
  glfwSetCursorPosCallback(window_,
                           [](GLFWwindow* w, double x, double y) { From(w).OnCursor(x, y); });
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double dx, double dy) {
    ImGui_ImplGlfw_ScrollCallback(w, dx, dy);
    From(w).OnScroll(dy);
  });
  glfwSetWindowFocusCallback(
      window_, [](GLFWwindow* w, int focused) { ImGui_ImplGlfw_WindowFocusCallback(w, focused); });
  glfwSetCursorEnterCallback(
      window_, [](GLFWwindow* w, int entered) { ImGui_ImplGlfw_CursorEnterCallback(w, entered); });
}

void ViewerWindow::OnKey(int key, int action, int mods) {
  (void)mods;
  // a panel's text field keeps its keys
  if (ImGui::GetIO().WantCaptureKeyboard) return;
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  const bool press = action == GLFW_PRESS;
  switch (key) {
    case GLFW_KEY_SPACE:
      if (press) TogglePlay();
      break;
    case GLFW_KEY_RIGHT:
      if (!playing_) StepOnce();
      break;
    case GLFW_KEY_LEFT:
      playing_ = false;
      if (session_.CurrentFrame() > 0) Seek(session_.CurrentFrame() - 1);
      break;
    case GLFW_KEY_HOME:
      playing_ = false;
      Seek(0);
      break;
    case GLFW_KEY_END:
      Seek(session_.FrameCount() - 1);
      break;
    case GLFW_KEY_S:
    case GLFW_KEY_F12:
      if (press) screenshot_requested_ = true;
      break;
    case GLFW_KEY_R:
      if (press) camera_ = OrbitCamera(session_.SceneCamera());
      break;
    case GLFW_KEY_ESCAPE:
      glfwSetWindowShouldClose(window_, GLFW_TRUE);
      break;
    default:
      break;
  }
}

bool ViewerWindow::SendPick(sdk::PickKind kind) {
  // the ray through the cursor as the events left it
  int width = 0, height = 0;
  glfwGetWindowSize(window_, &width, &height);
  sdk::PickEvent event{kind, RayThroughPixel(camera_.camera(), last_x_, last_y_, width, height)};
  event.ray.button = 0;
  event.ray.shift = shift_;
  return session_.Pick(event);
}

void ViewerWindow::OnMouseButton(int button, int action, int mods) {
  if (action == GLFW_PRESS) {
    // a press over a panel belongs to the panel, and so does the drag that follows
    if (ImGui::GetIO().WantCaptureMouse || drag_button_ >= 0) return;
    drag_button_ = button;
    drag_distance_ = 0.0;
    shift_ = (mods & GLFW_MOD_SHIFT) != 0;
    // the pick gesture's press goes to the world first: an object that takes it owns the drag
    drag_taken_ = button == GLFW_MOUSE_BUTTON_LEFT && SendPick(sdk::PickKind::kPress);
    if (drag_taken_) {
      ++drag_events_;
      message_ = "dragging: the object that took the press follows the pointer";
    }
    return;
  }
  if (action != GLFW_RELEASE || button != drag_button_) return;
  drag_button_ = -1;
  if (drag_taken_) {
    drag_taken_ = false;
    if (SendPick(sdk::PickKind::kRelease)) ++drag_events_;
    message_ = "drag released";
    return;
  }
  if (button != GLFW_MOUSE_BUTTON_LEFT || drag_distance_ > kClickSlop) return;
  // a click that did not drag, where no object took the press: offered to the world as a click
  ++picks_;
  message_ = SendPick(sdk::PickKind::kClick) ? "pick taken (applied at the next step)"
                                             : "no object takes picks here";
}

void ViewerWindow::OnCursor(double x, double y) {
  // the position is followed from the events, not queried: a query reports where the pointer is
  // now, past motion events still queued behind a press
  const double dx = x - last_x_, dy = y - last_y_;
  last_x_ = x;
  last_y_ = y;
  if (drag_button_ < 0) return;
  drag_distance_ += std::hypot(dx, dy);
  // a drag an object owns: every move is its, the camera stays put
  if (drag_taken_) {
    if (SendPick(sdk::PickKind::kMove)) ++drag_events_;
    return;
  }
  // small jitters of a click neither orbit nor pan
  if (drag_distance_ <= kClickSlop) return;
  int width = 0, height = 0;
  glfwGetWindowSize(window_, &width, &height);
  if (drag_button_ == GLFW_MOUSE_BUTTON_LEFT) {
    camera_.Orbit(dx, dy);
  } else {
    camera_.Pan(dx, dy, height);
  }
}

void ViewerWindow::OnScroll(double dy) {
  if (ImGui::GetIO().WantCaptureMouse) return;
  camera_.Zoom(dy);
}

void ViewerWindow::StepOnce() {
  sdk::Status ok = session_.Step(1);
  if (!ok.ok()) Fault(ok);
}

void ViewerWindow::Fault(const sdk::Status& why) {
  playing_ = false;
  error_ = why.message();
  // the world stopped part-way through the steps: show the newest kept frame instead, so the
  // picture, the time and the timeline agree
  const int newest = session_.FrameCount() - 1;
  if (session_.SeekFrame(newest).ok()) {
    error_ += " (showing frame " + std::to_string(newest) + ", the last one kept)";
  }
}

void ViewerWindow::Seek(int frame) {
  frame = std::clamp(frame, 0, std::max(0, session_.FrameCount() - 1));
  if (frame == session_.CurrentFrame()) return;
  sdk::Status ok = session_.SeekFrame(frame);
  if (!ok.ok()) error_ = ok.message();
}

std::optional<glm::dvec3> ViewerWindow::CenterOfMass(const std::string& object) {
  if (object.empty()) return std::nullopt;
  auto com = session_.ReadProbe(object, "center_of_mass");
  if (!com.ok() || com.value().size() < 3) return std::nullopt;
  return glm::dvec3(com.value()[0], com.value()[1], com.value()[2]);
}

// ---- panels ----

void ViewerWindow::PlaybackPanel(const DrawCounts& counts) {
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.85f);
  ImGui::Begin("Playback", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  // transport
  if (ImGui::Button(playing_ ? "Pause" : "Play", ImVec2(70, 0))) TogglePlay();
  ImGui::SameLine();
  ImGui::BeginDisabled(playing_);
  if (ImGui::Button("Step")) StepOnce();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::SetNextItemWidth(120);
  if (ImGui::DragInt("steps/frame", &speed_, 0.2f, 1, 100000, "%d",
                     ImGuiSliderFlags_AlwaysClamp | ImGuiSliderFlags_Logarithmic)) {
    speed_ = std::clamp(speed_, 1, 100000);
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("World steps taken per drawn frame while playing");
  // the timeline: scrubbing restores the kept frame exactly, and pauses
  int frame = session_.CurrentFrame();
  const int last = std::max(0, session_.FrameCount() - 1);
  ImGui::SetNextItemWidth(360);
  if (ImGui::SliderInt("##timeline", &frame, 0, last, "frame %d")) {
    playing_ = false;
    Seek(frame);
  }
  ImGui::Text("t = %.4f s   frame %d of %d   dt = %g s", session_.Time(), session_.CurrentFrame(),
              last, session_.TimeStep());
  // what the world and the viewer have to say, wrapped to the panel's width
  ImGui::PushTextWrapPos(370);
  const std::string status = session_.StatusLine();
  if (!status.empty() && error_.rfind(status, 0) != 0) ImGui::TextWrapped("%s", status.c_str());
  if (!error_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kErrorColor);
    ImGui::TextWrapped("stopped: %s", error_.c_str());
    ImGui::PopStyleColor();
  }
  if (!message_.empty()) ImGui::TextWrapped("%s", message_.c_str());
  ImGui::PopTextWrapPos();
  ImGui::Separator();
  ImGui::TextDisabled("%.1f ms/frame   %d spheres  %d cylinders  %d boxes", frame_ms_,
                      counts.spheres, counts.cylinders, counts.boxes);
  ImGui::TextDisabled("%d triangles  %d lines", counts.triangles, counts.lines);
  ImGui::TextDisabled("Space play/pause   Right step   Left back");
  ImGui::TextDisabled("Home first   End newest   S screenshot");
  ImGui::TextDisabled("R reset camera   Esc quit");
  ImGui::TextDisabled("drag: left orbit (or drag what takes it)");
  ImGui::TextDisabled("right pan   wheel zoom   click pick");
  ImGui::End();
}

void ViewerWindow::ObjectsPanel() {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(display.x - 370, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(360, std::min(display.y - 20.0f, 560.0f)),
                           ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.85f);
  ImGui::Begin("Objects");
  // widgets end a fixed distance from the right edge, so labels stay readable inside records
  ImGui::PushItemWidth(-11.0f * ImGui::GetFontSize());
  for (const sdk::ViewedObject& o : objects_) ObjectSection(o);
  ImGui::PopItemWidth();
  ImGui::End();
}

void ViewerWindow::ObjectSection(const sdk::ViewedObject& o) {
  ImGui::PushID(o.name.c_str());
  const std::string header = o.name + "  (" + o.kind + ")";
  const ImGuiTreeNodeFlags flags = o.kind == "simulator" ? ImGuiTreeNodeFlags_DefaultOpen : 0;
  if (auto it = expand_.lower_bound(o.name + ".");
      it != expand_.end() && it->rfind(o.name + ".", 0) == 0) {
    ImGui::SetNextItemOpen(true, ImGuiCond_Once);
  }
  if (ImGui::CollapsingHeader(header.c_str(), flags)) {
    ImGui::TextDisabled("%s", o.type_id.c_str());
    const bool has_com =
        std::find(o.probes.begin(), o.probes.end(), "center_of_mass") != o.probes.end();
    if (auto com = has_com ? CenterOfMass(o.name) : std::nullopt) {
      ImGui::Text("centre of mass [m]  %.4f, %.4f, %.4f", com->x, com->y, com->z);
    }
    for (const sdk::ParamSpec& spec : o.schema) ParamRow(o, spec);
    if (!o.probes.empty() && ImGui::TreeNode("probes")) {
      for (const std::string& probe : o.probes) {
        auto values = session_.ReadProbe(o.name, probe);
        if (!values.ok()) {
          ImGui::TextDisabled("%s: %s", probe.c_str(), values.status().message().c_str());
        } else if (values.value().size() <= 6) {
          std::string text;
          for (double v : values.value()) {
            char buf[32];
            std::snprintf(buf, sizeof(buf), text.empty() ? "%.5g" : ", %.5g", v);
            text += buf;
          }
          ImGui::Text("%s  %s", probe.c_str(), text.c_str());
        } else {
          ImGui::TextDisabled("%s  (%zu values)", probe.c_str(), values.value().size());
        }
      }
      ImGui::TreePop();
    }
  }
  ImGui::PopID();
}

void ViewerWindow::ParamRow(const sdk::ViewedObject& o, const sdk::ParamSpec& spec) {
  ImGui::PushID(spec.name);
  const std::string label = LabelOf(spec);
  auto got = session_.GetParam(o.name, spec.name);
  if (!got.ok()) {
    ImGui::TextDisabled("%s: %s", label.c_str(), got.status().message().c_str());
    ImGui::PopID();
    return;
  }
  // LIVE parameters get a widget of their type; the others are shown as text
  const std::string key = o.name + "." + spec.name;
  sdk::Value value = got.value();
  if (spec.flags & CHOREO_PARAM_LIVE) {
    const bool expand = expand_.count(key) > 0;
    // an opened tree is also scrolled to, while the panel's first layouts settle
    if (expand && frames_drawn_ < 3) ImGui::SetScrollHereY(0.0f);
    widgets_.set_expand(expand);
    // a refusal is kept in refusals_ and shown below
    if (widgets_.Edit(label, spec, value)) (void)CommitParam(o.name, spec, value);
  } else {
    ImGui::TextDisabled("%s = %s", label.c_str(), sdk::FormatValue(value).c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", TooltipOf(spec).c_str());
  }
  // a refusal stays under the widget until a value is taken
  if (auto it = refusals_.find(key); it != refusals_.end()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kErrorColor);
    ImGui::TextWrapped("%s", it->second.c_str());
    ImGui::PopStyleColor();
  }
  ImGui::PopID();
}

sdk::Status ViewerWindow::CommitParam(const std::string& object, const sdk::ParamSpec& spec,
                                      const sdk::Value& value) {
  // the kernel validates the value, a whole record list at once
  const std::string key = object + "." + spec.name;
  sdk::Status ok = session_.SetParam(object, spec.name, value);
  if (ok.ok()) {
    refusals_.erase(key);
  } else {
    refusals_[key] = ok.message();
  }
  return ok;
}

// ---- scripted edits (CHOREO_VIEWER_EDITS, for tests) ----

// `x` into a REAL or INT value; false for other types
bool SetNumber(const sdk::ParamSpec& spec, double x, sdk::Value& out) {
  if (spec.type == CHOREO_PARAM_REAL) {
    out = x;
  } else if (spec.type == CHOREO_PARAM_INT && x == std::floor(x) && std::fabs(x) < 9.2e18) {
    out = static_cast<int64_t>(x);
  } else {
    return false;
  }
  return true;
}

sdk::Result<ScriptedEdit> ParseScriptedEdit(const std::string& text) {
  auto bad = [&](const std::string& why) {
    return sdk::Status::Error("CHOREO_VIEWER_EDITS: edit '" + text + "' " + why);
  };
  ScriptedEdit e;
  const size_t dot = text.find('.');
  if (dot == std::string::npos || dot == 0) return bad("needs OBJECT.PARAM");
  e.object = text.substr(0, dot);
  size_t at = text.find_first_of("[=+-", dot + 1);
  e.param = text.substr(dot + 1, at == std::string::npos ? std::string::npos : at - dot - 1);
  if (at != std::string::npos && text[at] == '[') {
    const size_t close = text.find(']', at);
    if (close == std::string::npos) return bad("has no ']'");
    const std::string digits = text.substr(at + 1, close - at - 1);
    char* stop = nullptr;
    const unsigned long index = std::strtoul(digits.c_str(), &stop, 10);
    if (digits.empty() || *stop != '\0') return bad("has index '" + digits + "', not a number");
    e.index = index;
    at = close + 1;
    if (at < text.size() && text[at] == '.') {
      const size_t op = text.find_first_of("=+-", at + 1);
      e.field = text.substr(at + 1, op == std::string::npos ? std::string::npos : op - at - 1);
      at = op;
    }
  }
  if (at == std::string::npos || at >= text.size()) return bad("has no '=X', '+' or '-'");
  e.op = text[at];
  if (e.op == '=') {
    const std::string number = text.substr(at + 1);
    char* stop = nullptr;
    e.number = std::strtod(number.c_str(), &stop);
    if (number.empty() || *stop != '\0') return bad("sets '" + number + "', not a number");
  } else if (at + 1 != text.size()) {
    return bad("has text after '" + std::string(1, e.op) + "'");
  }
  return e;
}

// Applies one edit the way the widgets do: the value is read, changed as a drag, "add record" or
// "remove" would change it (AddRecord is theirs) and sent whole through CommitParam.
sdk::Status ViewerWindow::ApplyScriptedEdit(const std::string& text, const ScriptedEdit& e) {
  auto bad = [&](const std::string& why) {
    return sdk::Status::Error("CHOREO_VIEWER_EDITS: edit '" + text + "' " + why);
  };
  // the parameter's schema and its current value
  const sdk::ParamSpec* spec = nullptr;
  for (const sdk::ViewedObject& o : objects_) {
    if (o.name != e.object) continue;
    for (const sdk::ParamSpec& s : o.schema) {
      if (e.param == s.name) spec = &s;
    }
  }
  if (!spec) return bad("names no parameter '" + e.param + "' of an object '" + e.object + "'");
  if (!(spec->flags & CHOREO_PARAM_LIVE)) return bad("names a parameter that is not LIVE");
  auto got = session_.GetParam(e.object, e.param);
  if (!got.ok()) return got.status();
  sdk::Value value = got.value();
  auto* records = std::get_if<sdk::RecordList>(&value);
  auto* reals = std::get_if<std::vector<double>>(&value);
  const bool whole = !e.index, element = e.index && e.field.empty();
  bool fits = false;
  if (e.op == '+' && whole && records) {
    AddRecord(*records);
    fits = true;
  } else if (e.op == '-' && element && records) {
    if (*e.index >= records->size()) return bad("removes a record past the end");
    records->erase(records->begin() + static_cast<std::ptrdiff_t>(*e.index));
    fits = true;
  } else if (e.op == '=' && whole) {
    fits = SetNumber(*spec, e.number, value);
  } else if (e.op == '=' && element && reals) {
    if (*e.index >= reals->size()) return bad("sets an element past the end");
    (*reals)[*e.index] = e.number;
    fits = true;
  } else if (e.op == '=' && !element && records) {
    if (*e.index >= records->size()) return bad("sets a field of a record past the end");
    sdk::Record& record = (*records)[*e.index];
    for (uint32_t c = 0; c < spec->child_count; ++c) {
      auto it = record.fields.find(e.field);
      if (e.field == spec->children[c].name && it != record.fields.end()) {
        fits = SetNumber(spec->children[c], e.number, it->second);
      }
    }
    if (!fits) {
      return bad("names no REAL or INT field '" + e.field + "' of parameter '" + e.param + "'");
    }
  }
  if (!fits) {
    return bad("does not fit parameter '" + e.param + "' of type " +
               sdk::ParamTypeName(spec->type) +
               " (forms: P=X, P[I]=X, P[I].FIELD=X for REAL/INT, P+, P[I]-)");
  }
  return CommitParam(e.object, *spec, value);
}

void ViewerWindow::ApplyNextScriptedEdit() {
  // one edit per drawn frame, after the panels were drawn once, so each lands on a drawn panel
  if (next_edit_ >= edits_.size() || frames_drawn_ < 2) return;
  const std::string& text = edits_[next_edit_++];
  auto e = ParseScriptedEdit(text);
  sdk::Status ok = e.ok() ? ApplyScriptedEdit(text, e.value()) : e.status();
  if (!ok.ok()) {
    std::fprintf(stderr, "choreo view: edit '%s' refused: %s\n", text.c_str(),
                 ok.message().c_str());
    return;
  }
  auto now = session_.GetParam(e.value().object, e.value().param);
  std::fprintf(stderr, "choreo view: edit '%s' taken: %s = %s\n", text.c_str(),
               e.value().param.c_str(),
               now.ok() ? sdk::FormatValue(now.value()).c_str() : now.status().message().c_str());
}

void ViewerWindow::Labels(const sdk::DrawList& draw, const sdk::Camera& camera) {
  // labels sit under the panels, at their anchors' projections
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImDrawList* overlay = ImGui::GetBackgroundDrawList();
  for (const sdk::Primitive& p : draw.primitives) {
    if (p.type != sdk::PrimitiveType::kLabel || p.text.empty()) continue;
    auto at = ProjectToPixel(camera, p.a, static_cast<int>(display.x), static_cast<int>(display.y));
    if (!at) continue;
    const ImVec2 pos(static_cast<float>(at->x), static_cast<float>(at->y));
    overlay->AddText(ImVec2(pos.x + 1, pos.y + 1), IM_COL32(0, 0, 0, 160), p.text.c_str());
    overlay->AddText(pos, ToImColor(p.color), p.text.c_str());
  }
}

void ViewerWindow::Screenshot(int width, int height) {
  // the back buffer as drawn this frame, panels included
  sdk::Image image;
  glReadBuffer(GL_BACK);
  ReadPixels(width, height, image);
  sdk::Status ok = WritePng(options_.screenshot_path, image);
  message_ = ok.ok() ? "wrote " + options_.screenshot_path : ok.message();
  std::fprintf(stderr, "choreo view: %s\n", message_.c_str());
}

std::string ViewerWindow::ProbeFields() {
  // " object.probe=v0,v1,..." per logged probe, 17 digits, so a test can read exact values
  std::string out;
  char number[32];
  for (const std::string& key : logged_probes_) {
    const size_t dot = key.find('.');
    out += " " + key + "=";
    if (dot == std::string::npos) continue;
    auto values = session_.ReadProbe(key.substr(0, dot), key.substr(dot + 1));
    if (!values.ok()) continue;
    for (size_t i = 0; i < values.value().size(); ++i) {
      std::snprintf(number, sizeof number, "%s%.17g", i ? "," : "", values.value()[i]);
      out += number;
    }
  }
  return out;
}

void ViewerWindow::LogFrame(int current, int count, double time, double frame_ms, double step_ms,
                            const std::optional<glm::dvec3>& com, const std::string& probes,
                            bool was_playing) {
  if (!log_) return;
  std::fprintf(log_, "frame=%d playing=%d current=%d count=%d time=%.17g", frames_drawn_,
               was_playing ? 1 : 0, current, count, time);
  if (com) std::fprintf(log_, " com=%.17g,%.17g,%.17g", com->x, com->y, com->z);
  const sdk::Camera c = camera_.camera();
  std::fprintf(log_, " eye=%.17g,%.17g,%.17g target=%.17g,%.17g,%.17g picks=%d", c.eye.x, c.eye.y,
               c.eye.z, c.target.x, c.target.y, c.target.z, picks_);
  std::fprintf(log_, " up=%.17g,%.17g,%.17g fov=%.17g", c.up.x, c.up.y, c.up.z, c.vertical_fov);
  std::fprintf(log_, " drag_events=%d dragging=%d", drag_events_, drag_taken_ ? 1 : 0);
  std::fprintf(log_, " refusals=%zu ms=%.3f step_ms=%.3f%s\n", refusals_.size(), frame_ms, step_ms,
               probes.c_str());
  // the tests read the log while the window runs
  std::fflush(log_);
}

sdk::Status ViewerWindow::Loop() {
  using Clock = std::chrono::steady_clock;
  auto frame_start = Clock::now();
  while (!glfwWindowShouldClose(window_)) {
    glfwPollEvents();
    ApplyNextScriptedEdit();
    int fb_width = 0, fb_height = 0;
    glfwGetFramebufferSize(window_, &fb_width, &fb_height);
    if (fb_width <= 0 || fb_height <= 0) {
      // minimised: nothing to draw
      glfwWaitEventsTimeout(0.1);
      continue;
    }
    // the scene as it stands
    const sdk::Camera camera = camera_.camera();
    draw_.Clear();
    session_.BuildDrawList(draw_);
    scene_.Draw(draw_, camera, fb_width, fb_height);
    // the panels and labels over it
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    Labels(draw_, camera);
    PlaybackPanel(scene_.last_counts());
    ObjectsPanel();
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (screenshot_requested_) {
      screenshot_requested_ = false;
      Screenshot(fb_width, fb_height);
    }
    glfwSwapBuffers(window_);
    ++frames_drawn_;
    // what this frame showed, for the log, before playback moves on
    const bool was_playing = playing_;
    const int shown_frame = session_.CurrentFrame();
    const int shown_count = session_.FrameCount();
    const double shown_time = session_.Time();
    const std::optional<glm::dvec3> com = log_ ? CenterOfMass(com_object_) : std::nullopt;
    const std::string probes = log_ ? ProbeFields() : std::string();
    // playing: the world moves on by `speed_` steps per drawn frame; a fault pauses it
    const auto step_start = Clock::now();
    if (playing_) {
      sdk::Status ok = session_.Step(speed_);
      if (!ok.ok()) Fault(ok);
    }
    const auto now = Clock::now();
    const double step_ms = std::chrono::duration<double, std::milli>(now - step_start).count();
    frame_ms_ = std::chrono::duration<double, std::milli>(now - frame_start).count();
    frame_start = now;
    LogFrame(shown_frame, shown_count, shown_time, frame_ms_, step_ms, com, probes, was_playing);
    if (options_.max_frames > 0 && frames_drawn_ >= options_.max_frames) break;
  }
  return sdk::Status::Ok();
}

// ---- set-up and tear-down of the window's libraries, in reverse order on every path ----

struct GlfwLibrary {
  bool ok = false;
  GlfwLibrary() {
    glfwSetErrorCallback(RememberGlfwError);
    LastGlfwError().clear();
    ok = glfwInit() == GLFW_TRUE;
  }
  ~GlfwLibrary() {
    if (ok) glfwTerminate();
    // the callback lives in this module, which may be unloaded before GLFW is
    glfwSetErrorCallback(nullptr);
  }
};

struct GlfwWindow {
  GLFWwindow* window = nullptr;
  ~GlfwWindow() {
    if (window) glfwDestroyWindow(window);
  }
};

struct ImGuiLibrary {
  bool context = false, platform = false, renderer = false;
  ~ImGuiLibrary() {
    if (renderer) ImGui_ImplOpenGL3_Shutdown();
    if (platform) ImGui_ImplGlfw_Shutdown();
    if (context) ImGui::DestroyContext();
  }
};

GLFWwindow* OpenWindow(int width, int height, const std::string& title, int samples, bool visible) {
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_SAMPLES, samples);
  glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
  return glfwCreateWindow(std::max(16, width), std::max(16, height), title.c_str(), nullptr,
                          nullptr);
}

// the OpenGL renderer a window would get, from a hidden throw-away one ("" when none opens)
std::string ProbeRenderer() {
  GlfwWindow probe;
  probe.window = OpenWindow(16, 16, "render_gl probe", 0, false);
  if (!probe.window) return "";
  glfwMakeContextCurrent(probe.window);
  const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  std::string out = name ? name : "";
  glfwMakeContextCurrent(nullptr);
  return out;
}

bool IsSoftwareRenderer(const std::string& name) {
  for (const char* soft : {"llvmpipe", "softpipe", "swrast", "SWR"}) {
    if (name.find(soft) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

// ---- Viewer ----

sdk::FieldList<ViewerSettings> ViewerSettings::Fields() {
  using S = ViewerSettings;
  using T = SceneStyle;
  return sdk::Fields<S>(
      sdk::Field("msaa", &S::msaa, {0, 16},
                 "Multisample anti-aliasing samples per pixel (0 or 1: off); windows on a "
                 "software rasteriser such as Mesa's llvmpipe, or without a multisampled visual, "
                 "go without."),
      sdk::Field("vsync", &S::vsync, "Wait for the display's refresh between window frames."),
      sdk::Embed(
          &S::style,
          sdk::Fields<T>(sdk::Field("background", &T::background, "1", {0, 1},
                                    "Background colour, linear RGB in [0, 1]; it also tints the "
                                    "ambient light."),
                         sdk::Field("sun", &T::sun, "1", {-1, 1},
                                    "Direction towards the sun, per component in [-1, 1] "
                                    "(normalised; must be non-zero)."),
                         sdk::Field("grid", &T::grid, "Draw grid lines on planes."),
                         sdk::Field("grid_spacing", &T::grid_spacing, "m", {1e-3, 1e6},
                                    "Distance between grid lines on planes."))),
      sdk::Field("steps_per_frame", &S::steps_per_frame, {1, 100000},
                 "World steps per drawn frame while playing (the starting playback speed)."),
      sdk::Field("autoplay", &S::autoplay, "Start playing as soon as the window opens."));
}

Viewer::Viewer(const ViewerSettings& settings) : s_(settings) {
  if (!(glm::length(s_.style.sun) > 0.0)) {
    throw sdk::Error("parameter 'sun' = " + sdk::FormatValue(s_.style.sun) +
                     " must be a non-zero direction");
  }
  s_.style.sun = glm::normalize(s_.style.sun);
}

Viewer::~Viewer() {
  // the offscreen scene's GL objects go while their context is current
  if (offscreen_ && offscreen_->MakeCurrent().ok()) offscreen_scene_.reset();
  offscreen_.reset();
}

sdk::Ability* Viewer::FindAbility(std::string_view id) {
  if (id == sdk::InteractiveViewer::kAbilityId) return static_cast<sdk::InteractiveViewer*>(this);
  return sdk::Renderer::FindAbility(id);
}

std::string Viewer::offscreen_description() const {
  return offscreen_ ? offscreen_->description() : std::string();
}

sdk::Status Viewer::Render(const sdk::DrawList& draw, const sdk::Camera& camera, sdk::Image& out) {
  if (out.width < 1 || out.height < 1 || out.width > 16384 || out.height > 16384) {
    return sdk::Status::Error("image size " + std::to_string(out.width) + "x" +
                              std::to_string(out.height) + " is out of range [1, 16384] per side");
  }
  // the offscreen context is made on first use, and a machine without one is asked only once
  if (!offscreen_) {
    if (offscreen_error_.empty()) {
      auto context = OffscreenContext::Create();
      if (context.ok()) {
        auto scene = GlScene::Create(s_.style);
        if (scene.ok()) {
          offscreen_ = std::move(context.value());
          offscreen_scene_ = std::move(scene.value());
        } else {
          offscreen_error_ = scene.status().message();
        }
      } else {
        offscreen_error_ = context.status().message();
      }
    }
    if (!offscreen_) {
      return sdk::Status::Error("render_gl cannot draw offscreen frames on this machine (" +
                                offscreen_error_ +
                                "); use choreo.render_embree.tracer for offscreen frames");
    }
  }
  sdk::Status ok = offscreen_->MakeCurrent();
  if (ok.ok()) ok = offscreen_->BindTarget(out.width, out.height, s_.msaa);
  if (!ok.ok()) return ok;
  offscreen_scene_->Draw(draw, camera, out.width, out.height);
  offscreen_->ReadTarget(out);
  if (GLenum err = glGetError(); err != GL_NO_ERROR) {
    return sdk::Status::Error("render_gl: OpenGL error " + std::to_string(err) +
                              " while drawing an offscreen frame");
  }
  return sdk::Status::Ok();
}

sdk::Status Viewer::Run(sdk::ViewerSession& session, const sdk::ViewerOptions& options) {
  // GLFW: without a display, glfwInit fails and says why
  GlfwLibrary glfw;
  if (!glfw.ok) {
    return sdk::Status::Error("render_gl cannot open a window: GLFW found no display (" +
                              GlfwWhy() + ")");
  }
  // software rasterisers pay for every sample (Mesa's llvmpipe takes about three times as long
  // per frame with 4x multisampling), so their windows go without
  int samples = s_.msaa > 1 ? s_.msaa : 0;
  std::string note;
  if (samples > 0) {
    const std::string renderer = ProbeRenderer();
    if (IsSoftwareRenderer(renderer)) {
      samples = 0;
      note = "multisampling off on the software renderer " + renderer;
    }
  }
  // an OpenGL 3.3 core window, multisampled when the display offers it
  GlfwWindow window;
  window.window = OpenWindow(options.width, options.height, options.title, samples, true);
  if (!window.window && samples > 0) {
    window.window = OpenWindow(options.width, options.height, options.title, 0, true);
  }
  if (!window.window) {
    return sdk::Status::Error("render_gl cannot open an OpenGL 3.3 core window: " + GlfwWhy());
  }
  glfwMakeContextCurrent(window.window);
  glfwSwapInterval(s_.vsync ? 1 : 0);
  if (samples > 0) glEnable(GL_MULTISAMPLE);
  auto scene = GlScene::Create(s_.style);
  if (!scene.ok()) return scene.status();
  // Dear ImGui, fed by our callbacks and without an imgui.ini in the working folder
  ImGuiLibrary imgui;
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  imgui.context = true;
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  imgui.platform = ImGui_ImplGlfw_InitForOpenGL(window.window, false);
  imgui.renderer = imgui.platform && ImGui_ImplOpenGL3_Init("#version 330 core");
  if (!imgui.renderer) {
    return sdk::Status::Error("render_gl: Dear ImGui cannot start on this OpenGL context");
  }
  sdk::Status result = sdk::Status::Ok();
  {
    ViewerWindow app(session, options, s_, window.window, *scene.value(), note);
    result = app.Loop();
  }
  // the scene's GL objects go before the context
  scene.value().reset();
  return result;
}

}  // namespace choreo::render_gl
