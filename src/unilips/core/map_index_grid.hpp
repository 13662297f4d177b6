#pragma once
// Internal to MapIndex (map_index.cpp, map_index_queries.cpp): cell keys, blocks
// of cells and the cell coordinate of a point (the key hash is core::mixBits).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace unilips::core::grid {

constexpr int kBits = 21;                               // per axis in the packed key
constexpr int64_t kOffset = int64_t{1} << (kBits - 1);  // 2^20
constexpr int64_t kLimit = kOffset - 2;                 // |cell| <= kLimit (room for neighbours)
constexpr uint64_t kAxisMask = (uint64_t{1} << kBits) - 1;
constexpr uint64_t kEmpty = ~uint64_t{0};

inline uint64_t pack(int64_t x, int64_t y, int64_t z) {
  return (static_cast<uint64_t>(x + kOffset) << (2 * kBits)) |
         (static_cast<uint64_t>(y + kOffset) << kBits) | static_cast<uint64_t>(z + kOffset);
}

inline int64_t unpack(uint64_t key, int axis) {
  return static_cast<int64_t>((key >> ((2 - axis) * kBits)) & kAxisMask) - kOffset;
}

// Key of the block of cell (x, y, z) and the cell's place in it (blocks of 4 x 4 x 4 cells;
// >> and & round towards -infinity on negative coordinates, as blocks must).
constexpr int kBlockBits = 2;
constexpr std::size_t kBlockCells = std::size_t{1} << (3 * kBlockBits);
inline uint64_t blockKey(int64_t x, int64_t y, int64_t z) {
  return pack(x >> kBlockBits, y >> kBlockBits, z >> kBlockBits);
}
inline std::size_t localCell(int64_t x, int64_t y, int64_t z) {
  constexpr int64_t m = (1 << kBlockBits) - 1;
  return static_cast<std::size_t>(((x & m) << (2 * kBlockBits)) | ((y & m) << kBlockBits) |
                                  (z & m));
}

// Cell coordinate of v, clamped far outside the valid range for absurd values.
inline int64_t cellCoord(float v, float inv_cell) {
  double f = std::floor(static_cast<double>(v) * inv_cell);
  if (!(f >= -1e12)) f = -1e12;  // also NaN
  if (!(f <= 1e12)) f = 1e12;
  return static_cast<int64_t>(f);
}

}  // namespace unilips::core::grid
