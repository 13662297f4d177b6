#pragma once
// One array of values per scan point of every scan (labels, flags), held in memory or -- for the
// long logs of a run -- in a temporary file (FrameFile) and read back one scan at a time, so the
// stages that keep such arrays for the whole log do not grow with its length. Each scan's array
// is set once and read with get() (a copy: call it once per scan, not per point).
#include <atomic>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "unilips/pipeline/frame_file.hpp"

namespace unilips::pipeline {

template <class T>
class ScanValues {
 public:
  ScanValues() = default;                            // in memory
  ScanValues(std::vector<std::vector<T>> in_memory)  // NOLINT: implicit, as a vector of arrays
      : memory_(std::move(in_memory)) {}
  // In a new file `dir`/`stem`.<n>.tmp (n unique in the process), removed with the object.
  static ScanValues onDisk(const std::filesystem::path& dir, const std::string& stem) {
    static std::atomic<unsigned> next{0};
    ScanValues v;
    v.file_.reset(new FrameFile(dir / (stem + "." + std::to_string(next++) + ".tmp")));
    return v;
  }

  // Scans 0 .. n-1 (in a file: the scans not set yet read as empty).
  void resize(std::size_t n) {
    if (file_)
      size_ = n;
    else
      memory_.resize(n);
  }
  std::size_t size() const { return file_ ? size_ : memory_.size(); }
  bool empty() const { return size() == 0; }

  // Scan i's values (empty for a scan not set). Safe from several threads at once.
  std::vector<T> get(std::size_t i) const {
    if (!file_) return i < memory_.size() ? memory_[i] : std::vector<T>{};
    return i < size_ && file_->has(i) ? file_->template get<T>(i) : std::vector<T>{};
  }
  // Sets scan i < size() (resize first); once per scan in a file. Safe from several threads at
  // once for different scans. Throws std::out_of_range for i >= size().
  void set(std::size_t i, std::vector<T> values) {
    if (i >= size()) throw std::out_of_range("ScanValues::set: scan beyond size()");
    if (file_)
      file_->put(i, values);
    else
      memory_[i] = std::move(values);
  }

 private:
  // The file goes with its owner, however the owner is replaced (destroyed, assigned over).
  struct RemoveFile {
    void operator()(FrameFile* f) const {
      f->remove();
      delete f;
    }
  };
  std::vector<std::vector<T>> memory_;
  std::unique_ptr<FrameFile, RemoveFile> file_;
  std::size_t size_ = 0;
};

}  // namespace unilips::pipeline
