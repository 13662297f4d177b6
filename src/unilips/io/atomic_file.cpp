#include "unilips/io/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

#include "unilips/io/error.hpp"

namespace unilips::io {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& path, const fs::path& tmp, const std::string& why) {
  std::error_code ignored;
  if (!tmp.empty()) fs::remove(tmp, ignored);
  throw std::runtime_error(path.string() + ": cannot write (" + why + ")");
}

}  // namespace

AtomicFileWriter::AtomicFileWriter(fs::path path)
    : path_(std::move(path)), tmp_(path_.string() + ".tmp." + std::to_string(::getpid())) {
  const fs::path parent = path_.parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) fail(path_, {}, "cannot create folder " + parent.string() + ": " + ec.message());
  }
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (file_ == nullptr) fail(path_, {}, std::strerror(errno));
}

AtomicFileWriter::~AtomicFileWriter() {
  if (file_ == nullptr) return;
  std::fclose(file_);
  std::error_code ignored;
  fs::remove(tmp_, ignored);
}

void AtomicFileWriter::write(const void* data, std::size_t bytes) {
  if (file_ == nullptr) throw std::logic_error(path_.string() + ": written after commit");
  if (bytes == 0 || std::fwrite(data, 1, bytes, file_) == bytes) return;
  const int write_errno = errno;
  std::fclose(file_);
  file_ = nullptr;
  fail(path_, tmp_, std::strerror(write_errno));
}

void AtomicFileWriter::commit() {
  if (file_ == nullptr) throw std::logic_error(path_.string() + ": committed twice");
  const bool closed = std::fclose(file_) == 0;  // fclose flushes
  const int close_errno = errno;
  file_ = nullptr;
  if (!closed) fail(path_, tmp_, std::strerror(close_errno));
  std::error_code ec;
  fs::rename(tmp_, path_, ec);
  if (ec) fail(path_, tmp_, "rename: " + ec.message());
}

void writeFileAtomic(const fs::path& path, const void* data, std::size_t bytes) {
  AtomicFileWriter writer(path);
  writer.write(data, bytes);
  writer.commit();
}

void writeTextAtomic(const fs::path& path, std::string_view text) {
  writeFileAtomic(path, text.data(), text.size());
}

std::string readFileBytes(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, "is a folder, expected a file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  std::string bytes;
  if (std::fseek(f, 0, SEEK_END) == 0) {
    const long size = std::ftell(f);
    if (size > 0) bytes.reserve(static_cast<std::size_t>(size));
    std::rewind(f);
  }
  char buffer[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof(buffer), f)) > 0) bytes.append(buffer, n);
  const bool error = std::ferror(f) != 0;
  std::fclose(f);
  if (error) throw InputError(path, "read error");
  return bytes;
}

std::filesystem::path folderPath(const std::filesystem::path& out) {
  std::filesystem::path p = out.lexically_normal();
  if (!p.has_filename()) p = p.parent_path();
  return p;
}

std::filesystem::path partialPath(const std::filesystem::path& out) {
  const std::filesystem::path p = folderPath(out);
  return p.parent_path() / (p.filename().string() + ".partial");
}

}  // namespace unilips::io
