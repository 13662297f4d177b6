#pragma once
// Internal to the static map (static_map.cpp): voxel -> cell index of one tile part, open
// addressing with linear probing (power-of-two size, at most half full): one cache line per
// look-up where std::unordered_map chases a node. The insertion loop prefetches the slot of a
// point a few points ahead (prefetch, find) so that the misses of several points overlap
// instead of queueing one after the other.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "unilips/core/hash.hpp"
#include "unilips/core/voxel_hash_map.hpp"

namespace unilips::mapping::detail {

// splitmix64 finaliser of the packed voxel coordinates.
inline uint64_t voxelHash(const int (&v)[3]) {
  return core::mixBits(
      (static_cast<uint64_t>(static_cast<uint32_t>(v[0])) << 32 | static_cast<uint32_t>(v[1])) ^
      static_cast<uint64_t>(static_cast<uint32_t>(v[2])) * 0x9e3779b97f4a7c15ULL);
}

// Any voxel, its full coordinates in a 16-byte slot.
class FullVoxelCells {
 public:
  static constexpr uint32_t kFree = ~uint32_t{0};

  FullVoxelCells() : slots_(1 << 10), mask_((1 << 10) - 1) {}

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
  uint32_t find(const int (&v)[3], uint64_t hash) const {
    for (uint64_t h = hash & mask_;; h = (h + 1) & mask_) {
      const Slot& s = slots_[h];
      if (s.cell == kFree) return kFree;
      if (s.v[0] == v[0] && s.v[1] == v[1] && s.v[2] == v[2]) return s.cell;
    }
  }
  std::size_t size() const { return size_; }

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

// The voxels of one static map tile (256 x 256 columns of the x-y plane) in 8-byte slots: the
// voxel's column in the tile (x and y mod 256) and its height relative to the first voxel
// added (16 bits) in the low half, its cell in the high half (the 16-byte slots of full
// coordinates took the static map stage of the 1000-frame drive to 599 MB, these to 516). A
// voxel outside the first voxel's tile, or more than 32 k voxels above or below it (3.2 km at
// 0.1 m), goes to a FullVoxelCells made when first needed: any voxel is accepted, and the
// answers are those of one table.
class VoxelCells {
 public:
  static constexpr uint32_t kFree = ~uint32_t{0};

  VoxelCells() : slots_(1 << 10, kFreeSlot), mask_((1 << 10) - 1) {}

  // The cell of voxel v (hash: voxelHash(v)); a new voxel gets `fresh` (and `inserted` is set).
  uint32_t findOrAdd(const int (&v)[3], uint64_t hash, uint32_t fresh, bool& inserted) {
    if (!has_origin_) {
      has_origin_ = true;
      tile_x_ = v[0] >> kTileShift, tile_y_ = v[1] >> kTileShift, z0_ = v[2];
    }
    uint32_t key;
    if (!compactKey(v, key)) return spill().findOrAdd(v, hash, fresh, inserted);
    if (2 * (size_ + 1) > slots_.size()) grow();
    for (uint64_t h = hash & mask_;; h = (h + 1) & mask_) {
      uint64_t& s = slots_[h];
      if (s == kFreeSlot) {
        s = uint64_t{fresh} << 32 | key;
        ++size_;
        inserted = true;
        return fresh;
      }
      if (static_cast<uint32_t>(s) == key) {
        inserted = false;
        return static_cast<uint32_t>(s >> 32);
      }
    }
  }

  // The cell of voxel v, kFree when absent (read only).
  uint32_t find(const int (&v)[3], uint64_t hash) const {
    uint32_t key;
    if (!has_origin_) return kFree;
    if (!compactKey(v, key)) return spill_ ? spill_->find(v, hash) : kFree;
    for (uint64_t h = hash & mask_;; h = (h + 1) & mask_) {
      const uint64_t s = slots_[h];
      if (s == kFreeSlot) return kFree;
      if (static_cast<uint32_t>(s) == key) return static_cast<uint32_t>(s >> 32);
    }
  }

  // A hint: brings the home slot of `hash` into the cache.
  void prefetch(uint64_t hash) const { __builtin_prefetch(&slots_[hash & mask_]); }
  // Voxels in the 8-byte slots, and in the second table.
  std::size_t compactSize() const { return size_; }
  std::size_t spilledSize() const { return spill_ ? spill_->size() : 0; }

 private:
  static constexpr int kTileShift = 8;  // columns per tile side: 256 (static_map.cpp's tiles)
  static constexpr uint64_t kFreeSlot = ~uint64_t{0};  // cell kFree: never a cell

  // The low half of v's slot, false when v lies outside the origin's tile or height range.
  bool compactKey(const int (&v)[3], uint32_t& key) const {
    const int64_t dz = int64_t{v[2]} - z0_;
    if ((v[0] >> kTileShift) != tile_x_ || (v[1] >> kTileShift) != tile_y_ || dz < -32768 ||
        dz > 32767)
      return false;
    constexpr int kColumn = (1 << kTileShift) - 1;
    key = static_cast<uint32_t>(v[0] & kColumn) | static_cast<uint32_t>(v[1] & kColumn) << 8 |
          static_cast<uint32_t>(static_cast<uint16_t>(dz)) << 16;
    return true;
  }
  // The voxel of a slot's low half (the inverse of compactKey).
  void voxelOf(uint32_t key, int (&v)[3]) const {
    v[0] = tile_x_ * (1 << kTileShift) + static_cast<int>(key & 0xff);
    v[1] = tile_y_ * (1 << kTileShift) + static_cast<int>((key >> 8) & 0xff);
    v[2] = static_cast<int>(z0_ + static_cast<int16_t>(static_cast<uint16_t>(key >> 16)));
  }
  FullVoxelCells& spill() {
    if (!spill_) spill_ = std::make_unique<FullVoxelCells>();
    return *spill_;
  }
  void grow() {
    core::HugeVector<uint64_t> old(2 * slots_.size(), kFreeSlot);
    old.swap(slots_);
    mask_ = slots_.size() - 1;
    for (const uint64_t s : old) {
      if (s == kFreeSlot) continue;
      int v[3];
      voxelOf(static_cast<uint32_t>(s), v);
      uint64_t h = voxelHash(v) & mask_;
      while (slots_[h] != kFreeSlot) h = (h + 1) & mask_;
      slots_[h] = s;
    }
  }

  core::HugeVector<uint64_t> slots_;
  std::size_t size_ = 0;
  uint64_t mask_;
  bool has_origin_ = false;
  int tile_x_ = 0, tile_y_ = 0, z0_ = 0;  // the first voxel's tile and height
  std::unique_ptr<FullVoxelCells> spill_;
};

}  // namespace unilips::mapping::detail
