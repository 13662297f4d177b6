#include "unilips/io/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

#include "unilips/io/direct_file.hpp"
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
  file_ = std::make_unique<detail::DirectFileWriter>(tmp_);
  if (const int e = file_->error()) {
    file_.reset();
    fail(path_, {}, std::strerror(e));
  }
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!file_) return;
  file_.reset();
  std::error_code ignored;
  fs::remove(tmp_, ignored);
}

void AtomicFileWriter::write(const void* data, std::size_t bytes) {
  if (!file_) throw std::logic_error(path_.string() + ": written after commit");
  const int e = bytes == 0 ? 0 : file_->write(data, bytes);
  if (e == 0) return;
  file_.reset();
  fail(path_, tmp_, std::strerror(e));
}

void AtomicFileWriter::commit() {
  if (!file_) throw std::logic_error(path_.string() + ": committed twice");
  const int e = file_->close();
  file_.reset();
  if (e != 0) fail(path_, tmp_, std::strerror(e));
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
