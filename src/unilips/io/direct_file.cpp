#include "unilips/io/direct_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <vector>

namespace unilips::io::detail {
namespace {

// Direct writes take buffers, offsets and lengths in whole blocks of the device; 4 KiB suits
// every device in use (512-byte sectors included).
constexpr std::size_t kBlock = 4096;
constexpr std::size_t kStageBytes = std::size_t{1} << 20;  // bytes written per direct write

// The staging buffers, kept for the life of the program and handed from writer to writer: a
// fresh 1 MiB buffer per file would cost the page faults the direct writes save. As many exist
// as writers were ever open at once (one per writing thread, a few in all).
class StagePool {
 public:
  unsigned char* take() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        unsigned char* b = free_.back();
        free_.pop_back();
        return b;
      }
    }
    void* b = std::aligned_alloc(kBlock, kStageBytes);
    if (b == nullptr) throw std::bad_alloc();
    return static_cast<unsigned char*>(b);
  }
  void giveBack(unsigned char* b) {
    if (b == nullptr) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(b);
  }

 private:
  std::mutex mutex_;
  std::vector<unsigned char*> free_;
};

StagePool& pool() {
  static StagePool* p = new StagePool;  // never destroyed: writers may run at exit
  return *p;
}

}  // namespace

DirectFileWriter::DirectFileWriter(const std::filesystem::path& path) {
  constexpr int kFlags = O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC;
  fd_ = ::open(path.c_str(), kFlags | O_DIRECT, 0644);
  direct_ = fd_ >= 0;
  if (fd_ < 0 && errno == EINVAL) fd_ = ::open(path.c_str(), kFlags, 0644);  // e.g. tmpfs
  if (fd_ < 0) {
    error_ = errno;
    return;
  }
  stage_ = pool().take();
}

DirectFileWriter::~DirectFileWriter() {
  if (fd_ >= 0) ::close(fd_);
  pool().giveBack(stage_);
}

int DirectFileWriter::write(const void* data, std::size_t bytes) {
  if (fd_ < 0) return error_ ? error_ : EBADF;
  const auto* in = static_cast<const unsigned char*>(data);
  while (bytes > 0) {
    const std::size_t n = std::min(bytes, kStageBytes - staged_);
    std::memcpy(stage_ + staged_, in, n);
    staged_ += n, size_ += n, in += n, bytes -= n;
    if (staged_ == kStageBytes) {
      if (const int e = flushWhole()) return e;
    }
  }
  return 0;
}

int DirectFileWriter::close() {
  if (fd_ < 0) return error_ ? error_ : EBADF;
  int e = 0;
  if (direct_ && size_ < kMinDirectBytes) e = goBuffered();  // nothing was written yet
  if (!e && staged_ > 0) {
    if (direct_) {
      // The tail padded to a whole block, the file cut back to its size after.
      const std::size_t padded = (staged_ + kBlock - 1) / kBlock * kBlock;
      std::memset(stage_ + staged_, 0, padded - staged_);
      e = writeOut(stage_, padded);
      if (!e && ::ftruncate(fd_, static_cast<off_t>(size_)) != 0) e = errno;
    } else {
      e = writeOut(stage_, staged_);
    }
    staged_ = 0;
  }
  const int closed = ::close(fd_);
  if (!e && closed != 0) e = errno;
  fd_ = -1;
  pool().giveBack(stage_);
  stage_ = nullptr;
  return e;
}

int DirectFileWriter::flushWhole() {
  const int e = writeOut(stage_, staged_);
  staged_ = 0;
  return e;
}

int DirectFileWriter::writeOut(const unsigned char* data, std::size_t bytes) {
  while (bytes > 0) {
    const ssize_t n = ::write(fd_, data, bytes);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EINVAL && direct_) {  // refused at the first write: the page cache
      if (const int e = goBuffered()) return e;
      continue;
    }
    if (n < 0) return errno;
    if (n == 0) return EIO;
    data += n, bytes -= static_cast<std::size_t>(n);
    // A short direct write (a nearly full disk) leaves the rest unaligned: buffered from here.
    if (bytes > 0 && direct_) {
      if (const int e = goBuffered()) return e;
    }
  }
  return 0;
}

int DirectFileWriter::goBuffered() {
  const int flags = ::fcntl(fd_, F_GETFL);
  if (flags < 0 || ::fcntl(fd_, F_SETFL, flags & ~O_DIRECT) != 0) return errno;
  direct_ = false;
  return 0;
}

}  // namespace unilips::io::detail
