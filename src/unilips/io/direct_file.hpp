#pragma once
// Internal to io (atomic_file.cpp): a file written front to back past the page cache where the
// file system allows it (O_DIRECT). A run writes gigabytes of output it never reads back (per-scan
// labels, maps, checkpoints); through the page cache every 4 KiB page of them is first allocated
// and zeroed by the kernel, which on a virtual machine handing its free memory back to the host
// costs a host fault per page (2.5 s of CPU per GB here, against 0.1 s past the cache). The bytes
// on disk are the same either way.
#include <cstddef>
#include <cstdint>
#include <filesystem>

namespace unilips::io::detail {

class DirectFileWriter {
 public:
  // Files that end smaller than this go through the page cache, bytes: a direct write waits
  // for the device, and the smaller files (a frame's depth map, about 200 KB) are written from
  // the frames' compute tasks, where that wait would hold a core (on a slow disk, for longer
  // than the page faults it saves).
  static constexpr std::size_t kMinDirectBytes = std::size_t{256} << 10;

  // Creates (truncates) `path` for writing, with O_DIRECT when the file system takes it.
  // Returns without throwing; error() then holds the errno of a failed open.
  explicit DirectFileWriter(const std::filesystem::path& path);
  ~DirectFileWriter();  // closes the file if still open (no flush: an abandoned write)
  DirectFileWriter(const DirectFileWriter&) = delete;
  DirectFileWriter& operator=(const DirectFileWriter&) = delete;

  // 0, or the errno of the failed open.
  int error() const { return error_; }
  // Appends bytes; 0 or the errno of a failed write (the file is then unusable).
  int write(const void* data, std::size_t bytes);
  // Writes what is left, gives the file its exact size and closes it; 0 or an errno.
  int close();
  // Whether the bytes so far went past the page cache (for tests).
  bool direct() const { return direct_; }

 private:
  int flushWhole();  // writes the staged bytes, a whole number of blocks
  int writeOut(const unsigned char* data, std::size_t bytes);
  int goBuffered();  // drops O_DIRECT (a file system that refuses it at the first write)

  int fd_ = -1;
  int error_ = 0;
  bool direct_ = false;
  uint64_t size_ = 0;  // bytes appended so far
  unsigned char* stage_ = nullptr;
  std::size_t staged_ = 0;
};

}  // namespace unilips::io::detail
