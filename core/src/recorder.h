// Append-only, crash-safe recording of probes over time.
//
// File layout: a text header ("CHREC 1", then one line per field, then "end"), followed by
// frames. Each frame is one write(2): magic 'FRAM', u32 count of doubles, f64 time, the doubles,
// and a u64 FNV-1a checksum of them. A run killed at any point leaves every completed frame
// readable; the reader drops a trailing partial frame.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "choreo/sdk/status.h"

namespace choreo::core {

/// One recorded field: object name, field name, fixed sample shape.
struct RecordedField {
  std::string object;
  std::string field;
  std::vector<int64_t> shape;
  int64_t Size() const {
    int64_t n = 1;
    for (int64_t s : shape) n *= s;
    return n;
  }
};

class RecordingWriter {
 public:
  ~RecordingWriter();
  /// Creates (truncates) `path` and writes the header; the error names the path and errno text.
  /// `models`: each character object's model (object name, a built-in name or a file path), so a
  /// recording can be turned back into a motion of that character.
  static sdk::Result<std::unique_ptr<RecordingWriter>> Open(
      const std::string& path, double dt, int64_t every, std::vector<RecordedField> fields,
      const std::vector<std::pair<std::string, std::string>>& models = {});
  /// Appends one frame; `values` holds every field's sample, concatenated in field order.
  sdk::Status Append(double time, const std::vector<double>& values);
  const std::vector<RecordedField>& fields() const { return fields_; }
  const std::string& path() const { return path_; }
  int64_t every() const { return every_; }

 private:
  RecordingWriter() = default;
  int fd_ = -1;
  std::string path_;
  int64_t every_ = 1;
  int64_t total_ = 0;
  std::vector<RecordedField> fields_;
  std::vector<unsigned char> buffer_;
};

/// FNV-1a over raw bytes.
uint64_t Fnv1a(const void* data, size_t bytes, uint64_t seed = 0xcbf29ce484222325ull);

}  // namespace choreo::core
