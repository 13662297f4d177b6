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

void writeFileAtomic(const fs::path& path, const void* data, std::size_t bytes) {
  const fs::path parent = path.parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) fail(path, {}, "cannot create folder " + parent.string() + ": " + ec.message());
  }
  const fs::path tmp = fs::path(path.string() + ".tmp." + std::to_string(::getpid()));
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) fail(path, {}, std::strerror(errno));
  const bool written = bytes == 0 || std::fwrite(data, 1, bytes, f) == bytes;
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;  // fclose flushes
  if (!written || !closed) fail(path, tmp, std::strerror(written ? errno : write_errno));
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) fail(path, tmp, "rename: " + ec.message());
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
