// Recording: the probes marked recorded, sampled at the recorder's rate.
#include <filesystem>

#include "choreo/sdk/character_interface.h"
#include "world_impl.h"

namespace choreo::core {

void World::Impl::CollectRecordedFields(std::vector<RecordedField>& out) {
  for (Entry& e : entries) {
    for (const sdk::Probe& p : e.iface.probes) {
      if (!p.recorded) continue;
      sdk::ProbeValue value;
      p.read(ConstView(e), value);
      out.push_back({e.name, p.name, value.shape});
    }
  }
}

sdk::Status World::Impl::SampleRecording() {
  record_buffer.clear();
  sdk::ProbeValue value;
  for (Entry& e : entries) {
    for (const sdk::Probe& p : e.iface.probes) {
      if (!p.recorded) continue;
      sdk::Status ok = Guarded([&] { return "object " + e.Describe(); },
                               [&] { return "probe '" + p.name + "'"; },
                               [&] { p.read(ConstView(e), value); }, step);
      if (!ok.ok()) return ok;
      record_buffer.insert(record_buffer.end(), value.data.begin(), value.data.end());
    }
  }
  return recorder->Append(time, record_buffer);
}

sdk::Status World::Record(const std::string& path, int64_t every) {
  if (every < 1) {
    return sdk::Status::Error("record('" + path + "', every=" + std::to_string(every) +
                              "): every must be at least 1 step");
  }
  sdk::Status ok = Prepare();
  if (!ok.ok()) return ok;
  std::vector<RecordedField> fields;
  impl_->CollectRecordedFields(fields);
  std::vector<std::pair<std::string, std::string>> models;
  for (Entry& e : impl_->entries) {
    sdk::CharacterAbility* character = nullptr;
    try {
      character = e.owned.object ? e.owned.object->As<sdk::CharacterAbility>() : nullptr;
    } catch (const sdk::Error&) {
      // an ability of the wrong type is reported where the world uses it; here it only means
      // the recording cannot name the model
    }
    if (!character) continue;
    const sdk::CharacterModel& m = character->Model();
    // a built-in is named; a file is kept as an absolute path, so the recording reads the same
    // from any folder
    std::string source = m.source == "built-in" || m.source.empty() ? m.name : m.source;
    std::error_code ec;
    if (std::filesystem::exists(source, ec))
      source = std::filesystem::absolute(source, ec).string();
    models.emplace_back(e.name, source);
  }
  auto writer = RecordingWriter::Open(path, impl_->settings.dt, every, std::move(fields), models);
  if (!writer.ok()) return writer.status();
  impl_->recorder = std::move(writer).value();
  return impl_->SampleRecording();
}

void World::StopRecording() { impl_->recorder.reset(); }

}  // namespace choreo::core
