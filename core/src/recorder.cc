// Recording writer and reader.
#include "recorder.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

#include "choreo/core/world.h"

namespace choreo::core {

namespace {
constexpr uint32_t kFrameMagic = 0x4d415246u;  // "FRAM"
}

uint64_t Fnv1a(const void* data, size_t bytes, uint64_t seed) {
  const auto* p = static_cast<const unsigned char*>(data);
  uint64_t h = seed;
  for (size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

RecordingWriter::~RecordingWriter() {
  if (fd_ >= 0) close(fd_);
}

sdk::Result<std::unique_ptr<RecordingWriter>> RecordingWriter::Open(
    const std::string& path, double dt, int64_t every, std::vector<RecordedField> fields,
    const std::vector<std::pair<std::string, std::string>>& models) {
  int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return sdk::Status::Error("cannot write recording '" + path + "': " + std::strerror(errno));
  }
  std::unique_ptr<RecordingWriter> w(new RecordingWriter());
  w->fd_ = fd;
  w->path_ = path;
  w->every_ = every;
  w->fields_ = std::move(fields);
  std::ostringstream header;
  header.precision(17);
  header << "CHREC 1\ndt " << dt << "\nevery " << every << "\n";
  for (const RecordedField& f : w->fields_) {
    header << "field " << f.object << " " << f.field << " " << f.shape.size();
    for (int64_t s : f.shape) header << " " << s;
    header << "\n";
    w->total_ += f.Size();
  }
  // the rest of the line is the source, so paths may hold spaces
  for (const auto& [object, source] : models) header << "model " << object << " " << source << "\n";
  header << "end\n";
  const std::string text = header.str();
  if (write(fd, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
    return sdk::Status::Error("cannot write recording '" + path + "': " + std::strerror(errno));
  }
  return w;
}

sdk::Status RecordingWriter::Append(double time, const std::vector<double>& values) {
  if (static_cast<int64_t>(values.size()) != total_) {
    return sdk::Status::Error("recording '" + path_ + "': a frame has " +
                              std::to_string(values.size()) + " values, the header declares " +
                              std::to_string(total_) + " (a probe changed its shape)");
  }
  const uint32_t count = static_cast<uint32_t>(values.size());
  const size_t bytes = 8 + 8 + 8 * values.size() + 8;
  buffer_.resize(bytes);
  unsigned char* p = buffer_.data();
  std::memcpy(p, &kFrameMagic, 4);
  std::memcpy(p + 4, &count, 4);
  std::memcpy(p + 8, &time, 8);
  std::memcpy(p + 16, values.data(), 8 * values.size());
  uint64_t sum = Fnv1a(p + 8, 8 + 8 * values.size());
  std::memcpy(p + 16 + 8 * values.size(), &sum, 8);
  // one write per frame: what the kernel has accepted survives SIGKILL of this process
  size_t done = 0;
  while (done < bytes) {
    ssize_t n = write(fd_, p + done, bytes - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      return sdk::Status::Error("cannot append to recording '" + path_ + "': " +
                                std::strerror(errno));
    }
    done += static_cast<size_t>(n);
  }
  return sdk::Status::Ok();
}

sdk::Result<Recording> LoadRecording(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return sdk::Status::Error("cannot open recording '" + path + "': " + std::strerror(errno));
  auto bad = [&](const std::string& why) {
    return sdk::Status::Error("'" + path + "' is not a readable Choreo recording: " + why);
  };
  std::string line;
  if (!std::getline(in, line) || line != "CHREC 1") return bad("missing 'CHREC 1' header");
  Recording rec;
  std::vector<RecordedField> fields;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line == "end") break;
    std::istringstream s(line);
    std::string word;
    s >> word;
    if (word == "dt") {
      s >> rec.dt;
    } else if (word == "every") {
      s >> rec.every;
    } else if (word == "field") {
      RecordedField f;
      size_t rank = 0;
      s >> f.object >> f.field >> rank;
      f.shape.resize(rank);
      for (auto& d : f.shape) s >> d;
      if (!s) return bad("header line " + std::to_string(line_no) + " is malformed: " + line);
      fields.push_back(std::move(f));
    } else if (word == "model") {
      std::string object, source;
      s >> object;
      std::getline(s >> std::ws, source);
      rec.models.emplace_back(object, source);
    } else {
      return bad("header line " + std::to_string(line_no) + " is unknown: " + line);
    }
  }
  if (line != "end") return bad("header has no 'end' line");
  int64_t total = 0;
  for (const RecordedField& f : fields) total += f.Size();
  for (const RecordedField& f : fields) {
    auto it = rec.objects.begin();
    for (; it != rec.objects.end(); ++it) {
      if (it->first == f.object) break;
    }
    if (it == rec.objects.end()) {
      rec.objects.push_back({f.object, {}});
      it = rec.objects.end() - 1;
    }
    it->second.push_back({f.field, Recording::Field{f.shape, {}}});
  }
  // each header field's samples land in its object's group, in header order
  std::vector<std::vector<double>*> by_header;
  for (const RecordedField& f : fields) {
    for (auto& [name, list] : rec.objects) {
      if (name != f.object) continue;
      for (auto& [field, data] : list) {
        if (field == f.field) by_header.push_back(&data.data);
      }
    }
  }
  std::vector<double> values(static_cast<size_t>(total));
  while (true) {
    uint32_t head[2];
    in.read(reinterpret_cast<char*>(head), 8);
    if (in.gcount() == 0) break;
    double t = 0;
    uint64_t sum = 0;
    if (in.gcount() == 8 && head[0] == kFrameMagic && head[1] == total) {
      in.read(reinterpret_cast<char*>(&t), 8);
      in.read(reinterpret_cast<char*>(values.data()), 8 * total);
      in.read(reinterpret_cast<char*>(&sum), 8);
    }
    if (!in || head[0] != kFrameMagic || head[1] != total) {
      rec.truncated = true;
      break;
    }
    uint64_t check = Fnv1a(&t, 8);
    check = Fnv1a(values.data(), 8 * values.size(), check);
    if (check != sum) {
      rec.truncated = true;
      break;
    }
    rec.time.push_back(t);
    size_t at = 0;
    for (size_t i = 0; i < fields.size(); ++i) {
      by_header[i]->insert(by_header[i]->end(), values.begin() + at,
                           values.begin() + at + fields[i].Size());
      at += fields[i].Size();
    }
  }
  return rec;
}

}  // namespace choreo::core
