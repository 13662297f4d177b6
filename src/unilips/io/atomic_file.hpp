#pragma once
// Atomic file writes: the bytes go to "<path>.tmp.<pid>" in the same folder, which is then
// renamed over <path>. A reader never sees a half-written file under the final name, and a
// failed write leaves nothing behind. Parent folders are created. No fsync: we guard against
// crashes of our process, not of the machine. Files of 256 KiB and more bypass the page cache
// where the file system allows it (detail::DirectFileWriter): a run's outputs are not read
// back by the run, and caching them costs more than writing them.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string_view>

namespace unilips::io {
namespace detail {
class DirectFileWriter;
}

// The same written a piece at a time (a file too big to assemble in memory first): nothing
// appears under <path> until commit(); a writer destroyed uncommitted removes its temporary.
// Every member throws std::runtime_error naming <path> on failure (the temporary removed).
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::filesystem::path path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  void write(const void* data, std::size_t bytes);
  void commit();

 private:
  std::filesystem::path path_, tmp_;
  std::unique_ptr<detail::DirectFileWriter> file_;
};

// Throws std::runtime_error naming <path> when the folder cannot be created or the write or
// rename fails; the temporary file is removed first.
void writeFileAtomic(const std::filesystem::path& path, const void* data, std::size_t bytes);
void writeTextAtomic(const std::filesystem::path& path, std::string_view text);

// Reads a whole file into memory; throws InputError ("cannot open") when it cannot be read.
// The staging folder for an output folder built whole and renamed when complete: OUT.partial
// beside OUT (a trailing slash in OUT is ignored).
std::filesystem::path partialPath(const std::filesystem::path& out);
// OUT without a trailing slash (the name the finished folder gets).
std::filesystem::path folderPath(const std::filesystem::path& out);

std::string readFileBytes(const std::filesystem::path& path);

}  // namespace unilips::io
