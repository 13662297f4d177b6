#pragma once
// Random access to the scans of a log without holding them all: the stages after the LiDAR
// branch read each deskewed scan when they need it. A source is safe to read from several
// threads at once.
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

namespace unilips::core {

using ScanPoints = std::vector<Eigen::Vector3f>;

class ScanSource {
 public:
  virtual ~ScanSource() = default;
  virtual std::size_t size() const = 0;
  // Scan i's points (sensor frame, m); empty for a frame that was skipped. Kept alive by the
  // pointer: the source may drop its own copy.
  virtual std::shared_ptr<const ScanPoints> scan(std::size_t i) const = 0;
};

// Every scan in memory (tests, small logs).
class InMemoryScans final : public ScanSource {
 public:
  InMemoryScans() = default;
  InMemoryScans(std::vector<ScanPoints> scans) : scans_(std::move(scans)) {}  // NOLINT: implicit
  std::size_t size() const override { return scans_.size(); }
  std::shared_ptr<const ScanPoints> scan(std::size_t i) const override {
    return {std::shared_ptr<const ScanPoints>{}, &scans_.at(i)};  // aliasing: no ownership
  }
  const std::vector<ScanPoints>& all() const { return scans_; }

 private:
  std::vector<ScanPoints> scans_;
};

// Scans held elsewhere (no copy; the vector must outlive the source).
class BorrowedScans final : public ScanSource {
 public:
  explicit BorrowedScans(const std::vector<ScanPoints>& scans) : scans_(scans) {}
  std::size_t size() const override { return scans_.size(); }
  std::shared_ptr<const ScanPoints> scan(std::size_t i) const override {
    return {std::shared_ptr<const ScanPoints>{}, &scans_.at(i)};
  }

 private:
  const std::vector<ScanPoints>& scans_;
};

}  // namespace unilips::core
