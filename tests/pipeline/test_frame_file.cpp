#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <filesystem>
#include <fstream>
#include <numeric>

#include "unilips/pipeline/frame_file.hpp"
#include "unilips/pipeline/scan_store.hpp"
#include "unilips/pipeline/scan_values.hpp"

namespace unilips::pipeline {
namespace {
namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("unilips_test_frame_file_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Frame i holds i * 37 % 1000 values starting at i (frame 0 is empty).
std::vector<uint32_t> frameValues(std::size_t i) {
  std::vector<uint32_t> v(i * 37 % 1000);
  std::iota(v.begin(), v.end(), static_cast<uint32_t>(i));
  return v;
}

TEST(FrameFile, FramesWrittenFromSeveralThreadsInAnyOrderReadBackExactly) {
  const fs::path dir = freshDir("threads");
  FrameFile file(dir / "values.tmp");
  constexpr std::size_t kFrames = 200;
  // Reverse order, in parallel: slots and regions must not depend on the order of arrival.
  tbb::parallel_for(std::size_t{0}, kFrames, [&](std::size_t k) {
    file.put(kFrames - 1 - k, frameValues(kFrames - 1 - k));
  });
  ASSERT_EQ(file.frames(), kFrames);
  std::size_t bytes = 0;
  for (std::size_t i = 0; i < kFrames; ++i) {
    EXPECT_EQ(file.get<uint32_t>(i), frameValues(i)) << "frame " << i;
    EXPECT_EQ(file.written(i), frameValues(i).size() * sizeof(uint32_t));
    bytes += file.written(i);
  }
  EXPECT_EQ(fs::file_size(dir / "values.tmp"), bytes);  // no gaps, no overlaps
  file.remove();
  EXPECT_FALSE(fs::exists(dir / "values.tmp"));
  EXPECT_THROW(file.get<uint32_t>(3), std::logic_error);
  EXPECT_THROW(file.put(3, frameValues(3)), std::logic_error);
}

TEST(FrameFile, AFrameNotWrittenOrWrittenTwiceIsAnError) {
  const fs::path dir = freshDir("errors");
  FrameFile file(dir / "values.tmp");
  file.put(4, frameValues(4));
  EXPECT_EQ(file.frames(), 5u);
  EXPECT_THROW(file.get<uint32_t>(2), std::out_of_range);  // a slot below the highest, unwritten
  EXPECT_THROW(file.get<uint32_t>(5), std::out_of_range);
  EXPECT_THROW(file.put(4, frameValues(4)), std::logic_error);
  EXPECT_EQ(file.get<uint32_t>(4), frameValues(4));  // the failed second write changed nothing
}

TEST(FrameFile, AFileThatCannotBeCreatedIsNamed) {
  const fs::path dir = freshDir("bad");
  const fs::path blocker = dir / "not_a_folder";
  { std::ofstream(blocker) << "x"; }
  try {
    FrameFile file(blocker / "values.tmp");
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("not_a_folder"), std::string::npos) << e.what();
  }
}

TEST(ScanStore, ScansAppendedReadBackExactlyAndTheFileGoesWithRemove) {
  const fs::path dir = freshDir("scans");
  ScanStore store(dir / "scans.tmp");
  std::vector<core::ScanPoints> scans(6);
  for (std::size_t i = 0; i < scans.size(); ++i)
    for (std::size_t k = 0; k < i * 50; ++k)  // scan 0 empty, as a skipped frame
      scans[i].emplace_back(0.5f * k, -1.25f * i, 1e-3f * k * i);
  for (const auto& s : scans) store.append(s);
  ASSERT_EQ(store.size(), scans.size());
  for (std::size_t i = scans.size(); i-- > 0;) EXPECT_EQ(*store.scan(i), scans[i]) << i;
  store.remove();
  EXPECT_FALSE(fs::exists(dir / "scans.tmp"));
}

// The same values in memory and on disk; the files go with their (moved-to) owner.
TEST(ScanValues, InMemoryAndOnDiskHoldTheSameValues) {
  const fs::path dir = freshDir("values");
  std::vector<std::vector<uint16_t>> want(9);
  for (std::size_t i = 0; i < want.size(); ++i)
    for (std::size_t k = 0; k < 13 * i; ++k) want[i].push_back(static_cast<uint16_t>(i * 1000 + k));
  ScanValues<uint16_t> memory, disk = ScanValues<uint16_t>::onDisk(dir, "labels");
  ScanValues<uint16_t> other = ScanValues<uint16_t>::onDisk(dir, "labels");  // same stem
  memory.resize(want.size());
  disk.resize(want.size());
  other.resize(1);
  other.set(0, {7, 7});
  tbb::parallel_for(std::size_t{0}, want.size() - 1, [&](std::size_t i) {  // the last one unset
    memory.set(i, want[i]);
    disk.set(i, want[i]);
  });
  EXPECT_EQ(disk.size(), want.size());
  for (std::size_t i = 0; i + 1 < want.size(); ++i) {
    EXPECT_EQ(memory.get(i), want[i]) << i;
    EXPECT_EQ(disk.get(i), want[i]) << i;
  }
  EXPECT_TRUE(memory.get(want.size() - 1).empty());
  EXPECT_TRUE(disk.get(want.size() - 1).empty());
  EXPECT_TRUE(disk.get(100).empty());
  EXPECT_EQ(other.get(0), (std::vector<uint16_t>{7, 7}));  // a file of its own
  EXPECT_THROW(disk.set(want.size(), {}), std::out_of_range);
  EXPECT_THROW(memory.set(want.size(), {}), std::out_of_range);
  EXPECT_THROW(disk.set(0, want[0]), std::logic_error);  // once per scan on disk
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 2);
  {
    ScanValues<uint16_t> moved = std::move(disk);
    EXPECT_EQ(moved.get(3), want[3]);
  }
  other = ScanValues<uint16_t>{};
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 0);
  const ScanValues<uint16_t> from_vectors = want;  // the in-memory form of a vector of arrays
  EXPECT_EQ(from_vectors.get(4), want[4]);
}

}  // namespace
}  // namespace unilips::pipeline
