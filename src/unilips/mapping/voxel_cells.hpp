#pragma once
// Internal to the static map (static_map.cpp): voxel -> cell index of one tile part, open
// addressing with linear probing (power-of-two size, at most half full, 16-byte slots): one
// cache line per look-up where std::unordered_map chases a node. The insertion loop prefetches
// the slot of a point a few points ahead (prefetch, find) so that the misses of several points
// overlap instead of queueing one after the other.
#include <cstddef>
#include <cstdint>

#include "unilips/core/hash.hpp"
#include "unilips/core/voxel_hash_map.hpp"

namespace unilips::mapping::detail {

// splitmix64 finaliser of the packed voxel coordinates.
inline uint64_t voxelHash(const int (&v)[3]) {
  return core::mixBits(
      (static_cast<uint64_t>(static_cast<uint32_t>(v[0])) << 32 | static_cast<uint32_t>(v[1])) ^
      static_cast<uint64_t>(static_cast<uint32_t>(v[2])) * 0x9e3779b97f4a7c15ULL);
}

class VoxelCells {
 public:
  static constexpr uint32_t kFree = ~uint32_t{0};

  VoxelCells() : slots_(1 << 10), mask_((1 << 10) - 1) {}

  // The cell of voxel v (hash: voxelHash(v)); a new voxel gets `fresh` (and `inserted` is set).
  uint32_t findOrAdd(const int (&v)[3], uint64_t hash, uint32_t fresh, bool& inserted) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    for (uint64_t h = hash & mask_;; h = (h + 1) & mask_) {
      Slot& s = slots_[h];
      if (s.cell == kFree) {
        s = Slot{{v[0], v[1], v[2]}, fresh};
        ++size_;
        inserted = true;
        return fresh;
      }
      if (s.v[0] == v[0] && s.v[1] == v[1] && s.v[2] == v[2]) {
        inserted = false;
        return s.cell;
      }
    }
  }

  // The cell of voxel v, kFree when absent (read only).
  uint32_t find(const int (&v)[3], uint64_t hash) const {
    for (uint64_t h = hash & mask_;; h = (h + 1) & mask_) {
      const Slot& s = slots_[h];
      if (s.cell == kFree) return kFree;
      if (s.v[0] == v[0] && s.v[1] == v[1] && s.v[2] == v[2]) return s.cell;
    }
  }

  // A hint: brings the home slot of `hash` into the cache.
  void prefetch(uint64_t hash) const { __builtin_prefetch(&slots_[hash & mask_]); }

 private:
  struct Slot {
    int v[3] = {0, 0, 0};
    uint32_t cell = kFree;
  };
  void grow() {
    core::HugeVector<Slot> old(2 * slots_.size());
    old.swap(slots_);
    mask_ = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.cell == kFree) continue;
      uint64_t h = voxelHash(s.v) & mask_;
      while (slots_[h].cell != kFree) h = (h + 1) & mask_;
      slots_[h] = s;
    }
  }
  core::HugeVector<Slot> slots_;
  std::size_t size_ = 0;
  uint64_t mask_;
};

}  // namespace unilips::mapping::detail
