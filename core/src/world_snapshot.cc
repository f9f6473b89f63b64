// Snapshots (opaque bytes of every state array) and the state hash.
#include <cstring>

#include "world_impl.h"

namespace choreo::core {

namespace {
constexpr char kSnapshotMagic[8] = {'C', 'H', 'S', 'N', 'A', 'P', '0', '1'};
}  // namespace

std::string World::Snapshot() const {
  const Impl& w = *impl_;
  std::string out(kSnapshotMagic, 8);
  auto put = [&](const void* p, size_t n) { out.append(static_cast<const char*>(p), n); };
  uint64_t layout = 0;
  for (const Entry& e : w.entries) {
    layout = Fnv1a(e.name.data(), e.name.size(), layout ^ 0x9e37);
    layout = Fnv1a(e.type_id.data(), e.type_id.size(), layout);
  }
  const uint64_t sizes[4] = {w.q.size(), w.v.size(), w.aux.size(), w.cmd.size()};
  put(&layout, 8);
  put(sizes, sizeof(sizes));
  put(&w.time, 8);
  put(&w.step, 8);
  put(w.q.data(), 8 * w.q.size());
  put(w.v.data(), 8 * w.v.size());
  put(w.aux.data(), 8 * w.aux.size());
  put(w.cmd.data(), 8 * w.cmd.size());
  return out;
}

sdk::Status World::Restore(const std::string& bytes) {
  sdk::Status ok = Prepare();
  if (!ok.ok()) return ok;
  Impl& w = *impl_;
  const std::string fresh = Snapshot();
  const size_t header = 8 + 8 + 32 + 16;
  if (bytes.size() < header || std::memcmp(bytes.data(), kSnapshotMagic, 8) != 0) {
    return sdk::Status::Error("restore: these bytes are not a Choreo snapshot");
  }
  if (std::memcmp(bytes.data() + 8, fresh.data() + 8, 8 + 32) != 0 ||
      bytes.size() != fresh.size()) {
    return sdk::Status::Error(
        "restore: the snapshot was taken from a different scene (objects, types or state sizes "
        "differ)");
  }
  const char* p = bytes.data() + 48;
  std::memcpy(&w.time, p, 8);
  std::memcpy(&w.step, p + 8, 8);
  p += 16;
  auto get = [&](std::vector<double>& v) {
    std::memcpy(v.data(), p, 8 * v.size());
    p += 8 * v.size();
  };
  get(w.q);
  get(w.v);
  get(w.aux);
  get(w.cmd);
  w.fault.clear();
  for (Entry& e : w.entries) {
    ok = Guarded("object " + e.Describe(), "OnRestore", [&] {
      e.owned.object->OnRestore(w.ConstView(e));
      return sdk::Status::Ok();
    });
    if (!ok.ok()) return ok;
  }
  return sdk::Status::Ok();
}

uint64_t World::StateHash() const {
  const Impl& w = *impl_;
  uint64_t h = Fnv1a(&w.time, 8);
  h = Fnv1a(&w.step, 8, h);
  h = Fnv1a(w.q.data(), 8 * w.q.size(), h);
  h = Fnv1a(w.v.data(), 8 * w.v.size(), h);
  h = Fnv1a(w.aux.data(), 8 * w.aux.size(), h);
  h = Fnv1a(w.cmd.data(), 8 * w.cmd.size(), h);
  return h;
}

}  // namespace choreo::core
