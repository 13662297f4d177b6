// DirectFileWriter: the bytes on disk are exactly those appended, whatever the sizes of the
// pieces; large files leave nothing in the page cache where the file system takes O_DIRECT, and
// a file system that refuses it (tmpfs) gets the same bytes through the cache.
#include <fcntl.h>
#include <linux/magic.h>
#include <sys/mman.h>
#include <sys/vfs.h>
#include <unistd.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "io_test_util.hpp"
#include "unilips/io/atomic_file.hpp"
#include "unilips/io/direct_file.hpp"

namespace unilips::io {
namespace {
using namespace unilips::io::test;
using detail::DirectFileWriter;

std::string randomBytes(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xFF);
  return s;
}

// Writes `bytes` in pieces of random sizes up to max_piece (some empty).
void writeInPieces(DirectFileWriter& w, const std::string& bytes, std::size_t max_piece,
                   unsigned seed) {
  std::mt19937 rng(seed);
  std::size_t at = 0;
  while (at < bytes.size()) {
    const std::size_t n = std::min<std::size_t>(bytes.size() - at, rng() % (max_piece + 1));
    ASSERT_EQ(w.write(bytes.data() + at, n), 0);
    at += n;
  }
}

// Pages of the file held in the page cache (mincore over a mapping of it).
std::size_t cachedPages(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return SIZE_MAX;
  const auto size = static_cast<std::size_t>(::lseek(fd, 0, SEEK_END));
  std::size_t cached = 0;
  if (size > 0) {
    void* map = ::mmap(nullptr, size, PROT_READ, MAP_SHARED, fd, 0);
    const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    std::vector<unsigned char> resident((size + page - 1) / page);
    if (map != MAP_FAILED && ::mincore(map, size, resident.data()) == 0)
      for (unsigned char r : resident) cached += r & 1;
    else
      cached = SIZE_MAX;
    if (map != MAP_FAILED) ::munmap(map, size);
  }
  ::close(fd);
  return cached;
}

// Whether the folder's file system opens files with O_DIRECT.
bool takesDirect(const fs::path& dir) {
  const fs::path probe = dir / "probe";
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_DIRECT, 0644);
  if (fd >= 0) ::close(fd);
  fs::remove(probe);
  return fd >= 0;
}

TEST(DirectFile, EverySizeAndPieceSizeGivesTheExactBytes) {
  TempDir tmp;
  const std::size_t sizes[] = {
      0,      1,      4095,   4096,           4097,     65535,        65536,          65537,
      262143, 262144, 262145, (1u << 20) - 1, 1u << 20, 1u << 20 | 1, 3u << 20 | 1234};
  const std::size_t pieces[] = {1, 3000, 70000, 5u << 20};
  unsigned seed = 1;
  for (std::size_t size : sizes)
    for (std::size_t piece : pieces) {
      if (size > 70000 && piece == 1) continue;  // byte by byte is covered by the smaller sizes
      const std::string bytes = randomBytes(size, seed);
      const fs::path path = tmp / std::to_string(seed++);
      DirectFileWriter w(path);
      ASSERT_EQ(w.error(), 0);
      writeInPieces(w, bytes, piece, seed);
      ASSERT_EQ(w.close(), 0) << size << " bytes in pieces of up to " << piece;
      EXPECT_EQ(fs::file_size(path), size) << size << " bytes in pieces of up to " << piece;
      EXPECT_TRUE(readFileBytes(path) == bytes) << size << " bytes in pieces of up to " << piece;
    }
}

// Whether the folder lies on a file system kept in memory (tmpfs, ramfs): there every page of a
// file is resident, direct writes included.
bool inMemory(const fs::path& dir) {
  struct statfs s {};
  return ::statfs(dir.c_str(), &s) == 0 && (s.f_type == TMPFS_MAGIC || s.f_type == RAMFS_MAGIC);
}

TEST(DirectFile, LargeFilesBypassThePageCacheSmallOnesDoNot) {
  TempDir tmp;
  if (!takesDirect(tmp.path())) GTEST_SKIP() << tmp.path() << " does not take O_DIRECT";
  if (inMemory(tmp.path())) GTEST_SKIP() << tmp.path() << " is a file system in memory";
  const std::string large = randomBytes((2u << 20) + 777, 7);
  {
    DirectFileWriter w(tmp / "large");
    ASSERT_EQ(w.write(large.data(), large.size()), 0);
    EXPECT_TRUE(w.direct());
    ASSERT_EQ(w.close(), 0);
  }
  EXPECT_EQ(cachedPages(tmp / "large"), 0u);
  const std::string small = randomBytes(DirectFileWriter::kMinDirectBytes - 1, 8);
  {
    DirectFileWriter w(tmp / "small");
    ASSERT_EQ(w.write(small.data(), small.size()), 0);
    ASSERT_EQ(w.close(), 0);
    EXPECT_FALSE(w.direct());
  }
  EXPECT_EQ(cachedPages(tmp / "small"), (small.size() + 4095) / 4096);
  EXPECT_TRUE(readFileBytes(tmp / "large") == large);
  EXPECT_TRUE(readFileBytes(tmp / "small") == small);
}

TEST(DirectFile, AFileSystemWithoutODirectGetsTheSameBytes) {
  const fs::path shm = "/dev/shm";
  if (!fs::is_directory(shm) || takesDirect(shm)) GTEST_SKIP() << "no tmpfs without O_DIRECT";
  const fs::path path = shm / ("unilips_direct_" + std::to_string(::getpid()));
  const std::string bytes = randomBytes((1u << 20) + 5, 9);
  DirectFileWriter w(path);
  ASSERT_EQ(w.error(), 0);
  EXPECT_FALSE(w.direct());
  ASSERT_EQ(w.write(bytes.data(), bytes.size()), 0);
  ASSERT_EQ(w.close(), 0);
  EXPECT_TRUE(readFileBytes(path) == bytes);
  fs::remove(path);
}

TEST(DirectFile, AnUnopenableFileReportsItsErrno) {
  TempDir tmp;
  DirectFileWriter w(tmp / "no" / "such" / "folder" / "f");
  EXPECT_EQ(w.error(), ENOENT);
  EXPECT_EQ(w.write("x", 1), ENOENT);
  EXPECT_EQ(w.close(), ENOENT);
}

TEST(DirectFile, AnAtomicWriteOfALargeFileIsExactAndLeavesNoTemporary) {
  TempDir tmp;
  const std::string bytes = randomBytes((1u << 20) + 4097, 10);
  writeFileAtomic(tmp / "out" / "map.ply", bytes.data(), bytes.size());
  EXPECT_TRUE(readFileBytes(tmp / "out" / "map.ply") == bytes);
  EXPECT_EQ(listTree(tmp.path()), (std::vector<std::string>{"out", "out/map.ply"}));
}

}  // namespace
}  // namespace unilips::io
