#include "unilips/pipeline/scan_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace unilips::pipeline {
namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const char* what) {
  throw std::runtime_error(file.string() + ": " + what + ": " + std::strerror(errno));
}

}  // namespace

ScanStore::ScanStore(std::filesystem::path file) : file_(std::move(file)) {
  std::filesystem::create_directories(file_.parent_path());
  fd_ = ::open(file_.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail(file_, "cannot create the scan store");
}

ScanStore::~ScanStore() {
  if (fd_ >= 0) ::close(fd_);
}

void ScanStore::append(const core::ScanPoints& points) {
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
  const auto* bytes = reinterpret_cast<const char*>(points.data());
  const std::size_t total = points.size() * sizeof(Eigen::Vector3f);
  for (std::size_t done = 0; done < total;) {
    const ssize_t n = ::pwrite(fd_, bytes + done, total - done, static_cast<off_t>(end_ + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(file_, "cannot write the scan store");
    done += static_cast<std::size_t>(n);
  }
  offsets_.emplace_back(end_, points.size());
  end_ += total;
}

void ScanStore::remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::error_code ec;
  std::filesystem::remove(file_, ec);
}

std::shared_ptr<const core::ScanPoints> ScanStore::scan(std::size_t i) const {
  const auto [offset, count] = offsets_.at(i);
  auto points = std::make_shared<core::ScanPoints>(count);
  auto* bytes = reinterpret_cast<char*>(points->data());
  const std::size_t total = count * sizeof(Eigen::Vector3f);
  for (std::size_t done = 0; done < total;) {
    const ssize_t n = ::pread(fd_, bytes + done, total - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(file_, "cannot read the scan store");
    done += static_cast<std::size_t>(n);
  }
  return points;
}

}  // namespace unilips::pipeline
