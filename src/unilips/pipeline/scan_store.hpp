#pragma once
// The deskewed scans of a run in one file (OUT.partial/state/scans.tmp): the LiDAR branch
// appends each scan as it leaves f_mos, the later stages read them back one at a time, so the
// run's memory does not grow with the log's length (about 1.4 MB per hdl64 scan on disk). The
// file lives only for the run: a resumed run rebuilds it from the log and the poses.
#include "unilips/core/scan_source.hpp"
#include "unilips/pipeline/frame_file.hpp"

namespace unilips::pipeline {

class ScanStore final : public core::ScanSource {
 public:
  // Creates (truncates) the file; throws std::runtime_error naming it when it cannot.
  explicit ScanStore(std::filesystem::path file) : file_(std::move(file)) {}

  // Appends scan size() (sequentially; not with concurrent reads).
  void append(const core::ScanPoints& points) { file_.put(file_.frames(), points); }
  // Removes the file; later reads throw.
  void remove() { file_.remove(); }

  std::size_t size() const override { return file_.frames(); }
  std::shared_ptr<const core::ScanPoints> scan(std::size_t i) const override {
    return std::make_shared<const core::ScanPoints>(file_.get<Eigen::Vector3f>(i));
  }

 private:
  FrameFile file_;
};

}  // namespace unilips::pipeline
