#pragma once
// Per-point flags of every scan of a log (f_mos's moving flags), packed eight to a byte: the
// 108 M flags of a 1000-frame drive take 13.5 MB instead of 108 MB while the mapping stage
// reads them. A scan's flags read back as one byte per point, 0 or 1 (non-zero in = 1).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace unilips::core {

class ScanFlags {
 public:
  ScanFlags() = default;
  explicit ScanFlags(std::size_t scans) : bits_(scans), counts_(scans, 0) {}
  // Every scan's flags (one per point, or empty).
  ScanFlags(const std::vector<std::vector<uint8_t>>& flags)  // NOLINT: implicit, as the arrays
      : ScanFlags(flags.size()) {
    for (std::size_t i = 0; i < flags.size(); ++i) set(i, flags[i]);
  }

  std::size_t size() const { return counts_.size(); }
  bool empty() const { return counts_.empty(); }
  // Scan i's number of flags (its point count, or 0 when it has none).
  std::size_t count(std::size_t i) const { return counts_.at(i); }

  // Scan i's flags, one byte per point, 0 or 1; empty when the scan has none.
  std::vector<uint8_t> operator[](std::size_t i) const {
    const std::vector<uint64_t>& words = bits_.at(i);
    std::vector<uint8_t> out(counts_[i]);
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = (words[k >> 6] >> (k & 63)) & 1u;
    return out;
  }
  // Replaces scan i's flags (i < size(); std::out_of_range otherwise).
  void set(std::size_t i, const std::vector<uint8_t>& flags) {
    std::vector<uint64_t>& words = bits_.at(i);
    words.assign((flags.size() + 63) / 64, 0);
    for (std::size_t k = 0; k < flags.size(); ++k)
      if (flags[k]) words[k >> 6] |= uint64_t{1} << (k & 63);
    counts_[i] = flags.size();
  }
  bool operator==(const ScanFlags& o) const { return counts_ == o.counts_ && bits_ == o.bits_; }

 private:
  std::vector<std::vector<uint64_t>> bits_;  // per scan, bit k of word k / 64 = point k
  std::vector<std::size_t> counts_;          // per scan: its number of flags
};

}  // namespace unilips::core
