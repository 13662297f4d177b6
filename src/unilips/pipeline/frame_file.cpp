#include "unilips/pipeline/frame_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace unilips::pipeline {
namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const char* what) {
  throw std::runtime_error(file.string() + ": " + what + ": " + std::strerror(errno));
}

}  // namespace

FrameFile::FrameFile(std::filesystem::path file) : file_(std::move(file)) {
  if (file_.has_parent_path()) std::filesystem::create_directories(file_.parent_path());
  fd_ = ::open(file_.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail(file_, "cannot create the temporary frame file");
}

FrameFile::~FrameFile() {
  if (fd_ >= 0) ::close(fd_);
}

void FrameFile::write(std::size_t i, const void* data, std::size_t bytes) {
  uint64_t offset = 0;
  {
    std::lock_guard lock(mutex_);
    if (fd_ < 0) throw std::logic_error(file_.string() + ": written after removal");
    if (i < slots_.size() && slots_[i].written)
      throw std::logic_error(file_.string() + ": frame " + std::to_string(i) + " written twice");
    offset = end_;  // this frame's region, reserved: writers do not overlap
    end_ += bytes;
  }
  const auto* p = static_cast<const char*>(data);
  for (std::size_t done = 0; done < bytes;) {
    const ssize_t n = ::pwrite(fd_, p + done, bytes - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(file_, "cannot write the temporary frame file");
    done += static_cast<std::size_t>(n);
  }
  std::lock_guard lock(mutex_);  // visible to readers only once complete
  if (i >= slots_.size()) slots_.resize(i + 1);
  slots_[i] = Slot{offset, bytes, true};
}

FrameFile::Slot FrameFile::slot(std::size_t i) const {
  std::lock_guard lock(mutex_);
  if (fd_ < 0) throw std::logic_error(file_.string() + ": read after removal");
  if (i >= slots_.size() || !slots_[i].written)
    throw std::out_of_range(file_.string() + ": frame " + std::to_string(i) + " not written");
  return slots_[i];
}

void FrameFile::read(std::size_t i, void* data) const {
  const Slot s = slot(i);
  auto* p = static_cast<char*>(data);
  for (std::size_t done = 0; done < s.bytes;) {
    const ssize_t n = ::pread(fd_, p + done, s.bytes - done, static_cast<off_t>(s.offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(file_, "cannot read the temporary frame file");
    done += static_cast<std::size_t>(n);
  }
}

bool FrameFile::has(std::size_t i) const {
  std::lock_guard lock(mutex_);
  return i < slots_.size() && slots_[i].written;
}

std::size_t FrameFile::written(std::size_t i) const {
  return slot(i).bytes;
}

std::size_t FrameFile::frames() const {
  std::lock_guard lock(mutex_);
  return slots_.size();
}

void FrameFile::remove() {
  std::lock_guard lock(mutex_);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::error_code ec;
  std::filesystem::remove(file_, ec);
}

}  // namespace unilips::pipeline
