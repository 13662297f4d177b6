#pragma once
// Per-frame arrays of a run in one temporary file (OUT.partial/state/*.tmp): a stage writes each
// frame's array once, in any order and from several threads, and reads it back when it needs it,
// so what it keeps per scan point does not have to stay in memory for the whole log. The page
// cache holds what fits; the run's resident memory does not grow with the log.
#include <filesystem>
#include <mutex>
#include <type_traits>
#include <vector>

namespace unilips::pipeline {

class FrameFile {
 public:
  // Creates (truncates) the file; throws std::runtime_error naming it when it cannot.
  explicit FrameFile(std::filesystem::path file);
  ~FrameFile();
  FrameFile(const FrameFile&) = delete;
  FrameFile& operator=(const FrameFile&) = delete;

  // Stores frame i's bytes. Safe from several threads at once (each frame written once; writing
  // a frame again throws std::logic_error). Throws std::runtime_error naming the file on I/O
  // errors (a full disk).
  void write(std::size_t i, const void* data, std::size_t bytes);
  // Frame i's bytes into `data` (exactly written(i) bytes). Safe from several threads at once.
  // Throws std::out_of_range for a frame not written, std::runtime_error on I/O errors.
  void read(std::size_t i, void* data) const;
  // Whether frame i was written.
  bool has(std::size_t i) const;
  // Bytes stored for frame i; throws std::out_of_range for a frame not written.
  std::size_t written(std::size_t i) const;
  // Frames 0 .. frames() - 1 have a slot (the highest written index + 1).
  std::size_t frames() const;
  // Removes the file; later reads and writes throw.
  void remove();

  template <class T>
  void put(std::size_t i, const std::vector<T>& values) {
    static_assert(kPlainBytes<T>);
    write(i, values.data(), values.size() * sizeof(T));
  }
  template <class T>
  std::vector<T> get(std::size_t i) const {
    static_assert(kPlainBytes<T>);
    std::vector<T> values(written(i) / sizeof(T));
    read(i, values.data());
    return values;
  }

 private:
  // Values stored as their bytes (Eigen's fixed-size vectors are not trivially copyable by the
  // trait, but are plain bytes).
  template <class T>
  static constexpr bool kPlainBytes =
      std::is_standard_layout_v<T>&& std::is_trivially_destructible_v<T>;
  struct Slot {
    uint64_t offset = 0, bytes = 0;
    bool written = false;
  };
  Slot slot(std::size_t i) const;

  std::filesystem::path file_;
  int fd_ = -1;
  mutable std::mutex mutex_;  // guards slots_ and end_
  std::vector<Slot> slots_;
  uint64_t end_ = 0;
};

}  // namespace unilips::pipeline
