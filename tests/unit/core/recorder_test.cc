// Recordings: what is written reads back bit for bit; a torn last frame is dropped, not fatal.
#include "recorder.h"

#include <unistd.h>

#include <fstream>

#include <gtest/gtest.h>

#include "choreo/core/world.h"

namespace choreo::core {
namespace {

TEST(Recorder, RoundTripsFramesExactly) {
  const std::string path = ::testing::TempDir() + "/roundtrip.chrec";
  {
    auto w = RecordingWriter::Open(path, 0.01, 5, {{"a", "q", {2}}, {"b", "positions", {2, 3}}});
    ASSERT_TRUE(w.ok()) << w.status().message();
    for (int f = 0; f < 4; ++f) {
      std::vector<double> v(8);
      for (int i = 0; i < 8; ++i) v[i] = f * 10 + i + 0.1;
      ASSERT_TRUE(w.value()->Append(0.05 * f, v).ok());
    }
  }
  auto rec = LoadRecording(path);
  ASSERT_TRUE(rec.ok()) << rec.status().message();
  EXPECT_FALSE(rec.value().truncated);
  ASSERT_EQ(rec.value().time.size(), 4u);
  EXPECT_EQ(rec.value().every, 5);
  ASSERT_EQ(rec.value().objects.size(), 2u);
  const auto& pos = rec.value().objects[1].second[0].second;
  EXPECT_EQ(pos.shape, (std::vector<int64_t>{2, 3}));
  ASSERT_EQ(pos.data.size(), 24u);
  EXPECT_EQ(pos.data[6], 12.1);  // frame 1, first value of b
}

TEST(Recorder, DropsATornLastFrame) {
  const std::string path = ::testing::TempDir() + "/torn.chrec";
  {
    auto w = RecordingWriter::Open(path, 0.01, 1, {{"a", "q", {3}}});
    ASSERT_TRUE(w.ok());
    for (int f = 0; f < 3; ++f) ASSERT_TRUE(w.value()->Append(f, {1.0 * f, 2.0, 3.0}).ok());
  }
  // cut the file in the middle of the last frame, as a crash mid-write would
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const auto size = static_cast<off_t>(in.tellg());
  ASSERT_EQ(truncate(path.c_str(), size - 13), 0);
  auto rec = LoadRecording(path);
  ASSERT_TRUE(rec.ok());
  EXPECT_TRUE(rec.value().truncated);
  EXPECT_EQ(rec.value().time.size(), 2u);
}

TEST(Recorder, RefusesFilesThatAreNotRecordings) {
  const std::string path = ::testing::TempDir() + "/bogus.chrec";
  std::ofstream(path) << "hello\n";
  auto rec = LoadRecording(path);
  ASSERT_FALSE(rec.ok());
  EXPECT_NE(rec.status().message().find("not a readable Choreo recording"), std::string::npos);
  EXPECT_FALSE(LoadRecording("/nonexistent/x.chrec").ok());
}

TEST(Recorder, UnwritablePathIsAClearError) {
  auto w = RecordingWriter::Open("/nonexistent-dir/x.chrec", 0.01, 1, {});
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.status().message().find("cannot write recording '/nonexistent-dir/x.chrec'"),
            std::string::npos);
}

}  // namespace
}  // namespace choreo::core
