// Access to a world between steps: its objects, probes, actions, parameters, drawing and step
// reports.
#include "world_impl.h"

namespace choreo::core {

double World::time() const { return impl_->time; }
int64_t World::step_count() const { return impl_->step; }
const WorldSettings& World::settings() const { return impl_->settings; }

std::vector<ObjectInfo> World::Objects() const {
  std::vector<ObjectInfo> out;
  for (const Entry& e : impl_->entries) {
    ObjectInfo info{e.name, e.type_id, CHOREO_KIND_SIMULATOR, e.where, ""};
    if (e.info) {
      info.kind = e.kind();
      info.plugin_version = e.info->plugin_version;
    }
    out.push_back(std::move(info));
  }
  return out;
}

sdk::Result<uint32_t> World::Find(const std::string& name) const {
  return impl_->ResolveRef(sdk::ObjectRef{.name = name});
}

sdk::Result<uint32_t> World::Resolve(ObjectHandle handle) const {
  return impl_->ResolveRef(sdk::ObjectRef{handle.index, handle.generation, ""});
}

ObjectHandle World::HandleOf(uint32_t index) const {
  return {index, impl_->entries.at(index).generation};
}

uint32_t World::generation() const { return impl_->generation; }

sdk::Object* World::ObjectAt(uint32_t index) const {
  return index < impl_->entries.size() ? impl_->entries[index].owned.object : nullptr;
}

sdk::ConstStateView World::StateOf(uint32_t index) const { return impl_->StateOf(index); }
std::span<const double> World::CommandsOf(uint32_t index) const { return impl_->CommandsOf(index); }

std::vector<std::string> World::ProbeNames(uint32_t index) const {
  std::vector<std::string> out;
  for (const sdk::Probe& p : impl_->entries.at(index).iface.probes) out.push_back(p.name);
  return out;
}

std::vector<std::string> World::ActionNames(uint32_t index) const {
  std::vector<std::string> out;
  for (const sdk::Action& a : impl_->entries.at(index).iface.actions) out.push_back(a.name);
  return out;
}

sdk::Result<sdk::ProbeValue> World::ReadProbe(uint32_t index, const std::string& probe) {
  sdk::Status ok = Prepare();
  if (!ok.ok()) return ok;
  Entry& e = impl_->entries.at(index);
  for (const sdk::Probe& p : e.iface.probes) {
    if (p.name != probe) continue;
    sdk::ProbeValue out;
    ok = Guarded("object " + e.Describe(), ("probe '" + probe + "'").c_str(), [&] {
      p.read(impl_->ConstView(e), out);
      return sdk::Status::Ok();
    });
    if (!ok.ok()) return ok;
    return out;
  }
  std::string msg = "object " + e.Describe() + " has no probe '" + probe + "'";
  std::string nearest = NearestName(probe, ProbeNames(index));
  if (!nearest.empty()) msg += "; did you mean '" + nearest + "'?";
  return sdk::Status::Error(msg);
}

sdk::Status World::ApplyAction(uint32_t index, const std::string& action,
                               std::span<const double> args) {
  sdk::Status ok = Prepare();
  if (!ok.ok()) return ok;
  Entry& e = impl_->entries.at(index);
  for (const sdk::Action& a : e.iface.actions) {
    if (a.name != action) continue;
    // an action edits a copy, so a failing one leaves the state as it was
    std::vector<double> q(impl_->View(e).q.begin(), impl_->View(e).q.end());
    std::vector<double> v(impl_->View(e).v.begin(), impl_->View(e).v.end());
    std::vector<double> aux(impl_->View(e).aux.begin(), impl_->View(e).aux.end());
    ok = Guarded("object " + e.Describe(), ("action '" + action + "'").c_str(), [&] {
      return a.apply(sdk::StateView{q, v, aux}, args);
    });
    if (!ok.ok()) {
      return ok.message().rfind("object ", 0) == 0
                 ? ok
                 : sdk::Status::Error("object " + e.Describe() + ": " + ok.message());
    }
    sdk::StateView state = impl_->View(e);
    std::copy(q.begin(), q.end(), state.q.begin());
    std::copy(v.begin(), v.end(), state.v.begin());
    std::copy(aux.begin(), aux.end(), state.aux.begin());
    return Guarded("object " + e.Describe(), "OnRestore", [&] {
      e.owned.object->OnRestore(impl_->ConstView(e));
      return sdk::Status::Ok();
    });
  }
  std::string msg = "object " + e.Describe() + " has no action '" + action + "'";
  std::string nearest = NearestName(action, ActionNames(index));
  if (!nearest.empty()) msg += "; did you mean '" + nearest + "'?";
  return sdk::Status::Error(msg);
}

sdk::Result<std::vector<ChoreoParamSpec>> World::Schema(uint32_t index) const {
  const Entry& e = impl_->entries.at(index);
  const FactoryInfo* info = e.info;
  if (!info) {
    auto found = impl_->registry->Find(e.type_id);
    if (!found.ok()) return found.status();
    info = found.value();
  }
  return std::vector<ChoreoParamSpec>(info->factory->params,
                                      info->factory->params + info->factory->param_count);
}

sdk::Result<sdk::Value> World::GetParam(uint32_t index, const std::string& name) const {
  const Entry& e = impl_->entries.at(index);
  auto schema = Schema(index);
  if (!schema.ok()) return schema.status();
  for (const ChoreoParamSpec& spec : schema.value()) {
    if (spec.name != name) continue;
    if (impl_->prepared) return e.params.Get(name);
    auto it = e.raw.find(name);
    if (it != e.raw.end()) return it->second;
    return DefaultValue(spec);
  }
  std::vector<std::string> names;
  for (const ChoreoParamSpec& spec : schema.value()) names.push_back(spec.name);
  std::string msg = "object " + e.Describe() + " has no parameter '" + name + "'";
  std::string nearest = NearestName(name, names);
  if (!nearest.empty()) msg += "; did you mean '" + nearest + "'?";
  return sdk::Status::Error(msg);
}

sdk::Status World::SetParam(uint32_t index, const std::string& name, const sdk::Value& value) {
  Entry& e = impl_->entries.at(index);
  auto current = GetParam(index, name);
  if (!current.ok()) return current.status();
  if (!impl_->prepared) {
    e.raw[name] = value;
    return sdk::Status::Ok();
  }
  const auto schema = Schema(index);
  for (const ChoreoParamSpec& spec : schema.value()) {
    if (spec.name != name) continue;
    if (!(spec.flags & CHOREO_PARAM_LIVE)) {
      return sdk::Status::Error("object " + e.Describe() + ": parameter '" + name +
                                "' is not live; it can only be set before the world starts");
    }
    auto v = ValidateValue(spec, value);
    if (!v.ok()) return sdk::Status::Error("object " + e.Describe() + ": " + v.status().message());
    sdk::Status ok = Guarded("object " + e.Describe(), "SetLiveParam",
                             [&] { return e.owned.object->SetLiveParam(name, v.value()); });
    if (!ok.ok()) return sdk::Status::Error("object " + e.Describe() + ": " + ok.message());
    e.params.Set(name, v.value());
    return sdk::Status::Ok();
  }
  return sdk::Status::Error("unreachable");
}

void World::BuildDrawList(sdk::DrawList& out) const {
  for (const Entry& e : impl_->entries) {
    if (!e.owned.object) continue;
    // a failing Draw leaves that object out of the frame; the log says why
    sdk::Status ok = Guarded("object " + e.Describe(), "Draw", [&] {
      e.owned.object->Draw(impl_->ConstView(e), out);
      return sdk::Status::Ok();
    });
    if (!ok.ok()) Log(sdk::LogLevel::kWarning, ok.message());
  }
}

const std::vector<std::string>& World::warnings() const { return impl_->warnings; }

sdk::Result<SimulatorReport> World::StepReportOf(uint32_t index) const {
  const Impl& w = *impl_;
  if (index >= w.entries.size()) {
    return sdk::Status::Error("step report: no object at index " + std::to_string(index));
  }
  const Entry& e = w.entries[index];
  if (e.info && e.kind() != CHOREO_KIND_SIMULATOR) {
    return sdk::Status::Error("step report: object " + e.Describe() + " is " +
                              Article(KindName(e.kind())) + "; only simulators have one");
  }
  return index < w.run_reports.size() ? w.run_reports[index] : SimulatorReport{};
}

}  // namespace choreo::core
