// Recording: the probes marked recorded, sampled at the recorder's rate.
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
  auto writer = RecordingWriter::Open(path, impl_->settings.dt, every, std::move(fields));
  if (!writer.ok()) return writer.status();
  impl_->recorder = std::move(writer).value();
  return impl_->SampleRecording();
}

void World::StopRecording() { impl_->recorder.reset(); }

}  // namespace choreo::core
