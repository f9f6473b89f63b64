// ViewerSession over a world (see view_session.h).
#include "view_session.h"

#include "choreo/core/schema_json.h"
#include "render_output.h"

namespace choreo::app {

using core::KindName;

ViewSession::ViewSession(core::World& world, int max_frames) : world_(world), max_frames_(max_frames) {
  history_.push_back(world_.Snapshot());
}

double ViewSession::Time() const { return world_.time(); }
double ViewSession::TimeStep() const { return world_.settings().dt; }

sdk::Status ViewSession::Step(int steps) {
  // stepping from an earlier frame continues from the newest one
  if (current_ != FrameCount() - 1) {
    sdk::Status ok = SeekFrame(FrameCount() - 1);
    if (!ok.ok()) return ok;
  }
  sdk::Status ok = world_.Step(steps);
  if (!ok.ok()) {
    status_ = ok.message();
    return ok;
  }
  if (FrameCount() >= max_frames_) {
    status_ = "timeline full (" + std::to_string(max_frames_) + " frames): oldest frames dropped";
    history_.erase(history_.begin());
  }
  history_.push_back(world_.Snapshot());
  current_ = FrameCount() - 1;
  return sdk::Status::Ok();
}

sdk::Status ViewSession::SeekFrame(int frame) {
  if (frame < 0 || frame >= FrameCount()) {
    return sdk::Status::Error("frame " + std::to_string(frame) + " is outside the timeline [0, " +
                              std::to_string(FrameCount() - 1) + "]");
  }
  sdk::Status ok = world_.Restore(history_[frame]);
  if (ok.ok()) current_ = frame;
  return ok;
}

void ViewSession::BuildDrawList(sdk::DrawList& out) { world_.BuildDrawList(out); }

sdk::Camera ViewSession::SceneCamera() {
  sdk::DrawList draw;
  world_.BuildDrawList(draw);
  return FrameCamera(world_, draw);
}

std::vector<sdk::ViewedObject> ViewSession::Objects() {
  std::vector<sdk::ViewedObject> out;
  const auto objects = world_.Objects();
  for (uint32_t i = 0; i < objects.size(); ++i) {
    sdk::ViewedObject v{objects[i].name, objects[i].type_id, KindName(objects[i].kind), {}, {}};
    auto schema = world_.Schema(i);
    if (schema.ok()) v.schema = schema.value();
    v.probes = world_.ProbeNames(i);
    out.push_back(std::move(v));
  }
  return out;
}

sdk::Result<sdk::Value> ViewSession::GetParam(const std::string& object, const std::string& name) {
  auto i = world_.Find(object);
  if (!i.ok()) return i.status();
  return world_.GetParam(i.value(), name);
}

sdk::Status ViewSession::SetParam(const std::string& object, const std::string& name, const sdk::Value& value) {
  auto i = world_.Find(object);
  if (!i.ok()) return i.status();
  sdk::Status ok = world_.SetParam(i.value(), name, value);
  status_ = ok.ok() ? object + "." + name + " = " + sdk::FormatValue(value) : ok.message();
  return ok;
}

sdk::Result<std::vector<double>> ViewSession::ReadProbe(const std::string& object, const std::string& probe) {
  auto i = world_.Find(object);
  if (!i.ok()) return i.status();
  auto v = world_.ReadProbe(i.value(), probe);
  if (!v.ok()) return v.status();
  return v.value().data;
}

bool ViewSession::Pick(const sdk::PickEvent& event) {
  const auto objects = world_.Objects();
  // moves and the release belong to the object that took the press, and to nobody else
  if (event.kind == sdk::PickKind::kMove || event.kind == sdk::PickKind::kRelease) {
    if (drag_owner_ < 0) return false;
    const uint32_t owner = static_cast<uint32_t>(drag_owner_);
    world_.ObjectAt(owner)->As<sdk::PickTarget>()->OnPickEvent(event);
    if (event.kind == sdk::PickKind::kRelease) {
      drag_owner_ = -1;
      status_ = "drag: '" + objects[owner].name + "' released";
    }
    return true;
  }
  // a press while a drag is held (a lost release): the old owner hears its drag end first
  if (event.kind == sdk::PickKind::kPress && drag_owner_ >= 0) {
    Pick({sdk::PickKind::kRelease, event.ray});
  }
  // a click or a press: offered to every object that takes picks, whatever its kind, in order
  for (uint32_t i = 0; i < objects.size(); ++i) {
    auto* target = world_.ObjectAt(i)->As<sdk::PickTarget>();
    if (!target || !target->OnPickEvent(event)) continue;
    if (event.kind == sdk::PickKind::kPress) {
      drag_owner_ = static_cast<int>(i);
      status_ = "drag: '" + objects[i].name + "' took the press";
    } else {
      status_ = "pick: '" + objects[i].name + "' took the click (applied at the next step)";
    }
    return true;
  }
  return false;
}

}  // namespace choreo::app
