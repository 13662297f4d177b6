#pragma once
// The deskewed scans of a run in one file (OUT.partial/state/scans.bin): the LiDAR branch
// appends each scan as it leaves f_mos, the later stages read them back one at a time, so the
// run's memory does not grow with the log's length (about 1.4 MB per hdl64 scan on disk). The
// file lives only for the run: a resumed run rebuilds it from the log and the poses.
#include <filesystem>
#include <mutex>

#include "unilips/core/scan_source.hpp"

namespace unilips::pipeline {

class ScanStore final : public core::ScanSource {
 public:
  // Creates (truncates) the file; throws std::runtime_error naming it when it cannot.
  explicit ScanStore(std::filesystem::path file);
  ~ScanStore() override;
  ScanStore(const ScanStore&) = delete;
  ScanStore& operator=(const ScanStore&) = delete;

  // Appends scan size() (sequentially; not with concurrent reads).
  void append(const core::ScanPoints& points);
  // Removes the file; later reads throw.
  void remove();

  std::size_t size() const override { return offsets_.size(); }
  std::shared_ptr<const core::ScanPoints> scan(std::size_t i) const override;

 private:
  std::filesystem::path file_;
  int fd_ = -1;
  std::vector<std::pair<uint64_t, uint64_t>> offsets_;  // byte offset, points
  uint64_t end_ = 0;
};

}  // namespace unilips::pipeline
