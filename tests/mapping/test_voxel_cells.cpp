// The static map's voxel table: findOrAdd and the read-only find (used to prefetch cells) agree
// with a std::map reference through many growths, negative coordinates included, for voxels in
// the 8-byte slots (one tile, heights within 32 k of the first voxel's) and for those beyond
// (other tiles, heights farther away).
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <random>
#include <tuple>

#include "unilips/mapping/voxel_cells.hpp"

using namespace unilips;
using mapping::detail::VoxelCells;

namespace {

// Adds `count` voxels drawn by `draw` (repeats included), checking find before and findOrAdd at
// every step, then find for every voxel; returns the table.
VoxelCells checkAgainstMap(int count, const std::function<void(int (&)[3])>& draw) {
  VoxelCells cells;
  std::map<std::tuple<int, int, int>, uint32_t> ref;
  for (int k = 0; k < count; ++k) {
    int v[3];
    draw(v);
    const uint64_t hash = mapping::detail::voxelHash(v);
    const auto it = ref.find({v[0], v[1], v[2]});
    // Before the insertion: find sees exactly the voxels added so far.
    EXPECT_EQ(cells.find(v, hash), it == ref.end() ? VoxelCells::kFree : it->second);
    cells.prefetch(hash);  // a hint only
    bool inserted = false;
    const auto fresh = static_cast<uint32_t>(ref.size());
    const uint32_t cell = cells.findOrAdd(v, hash, fresh, inserted);
    EXPECT_EQ(inserted, it == ref.end());
    if (inserted) {
      EXPECT_EQ(cell, fresh);
      ref[{v[0], v[1], v[2]}] = fresh;
    } else {
      EXPECT_EQ(cell, it->second);
    }
    if (::testing::Test::HasFailure()) break;
  }
  for (const auto& [key, cell] : ref) {
    const int v[3] = {std::get<0>(key), std::get<1>(key), std::get<2>(key)};
    EXPECT_EQ(cells.find(v, mapping::detail::voxelHash(v)), cell);
  }
  EXPECT_EQ(cells.compactSize() + cells.spilledSize(), ref.size());
  return cells;
}

}  // namespace

TEST(VoxelCells, FindAgreesWithFindOrAddThroughGrowth) {
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> u(-300, 300);
  // Across tiles (256 columns a side): the first voxel's tile in the 8-byte slots, the rest
  // beyond.
  const VoxelCells cells = checkAgainstMap(
      200000, [&](int(&v)[3]) { v[0] = u(rng), v[1] = u(rng), v[2] = u(rng) / 30; });
  EXPECT_GT(cells.compactSize(), 3000u);
  EXPECT_GT(cells.spilledSize(), 50000u);  // the tables grew many times over their 1024 slots
}

TEST(VoxelCells, OneTileUsesTheSmallSlotsWithinTheirHeightRange) {
  std::mt19937 rng(4);
  // One tile of negative columns (x in [-512, -257], y in [256, 511]), heights around the first
  // voxel's: every voxel in the 8-byte slots, through many growths.
  std::uniform_int_distribution<int> col(0, 255), height(-200, 200);
  bool first = true;
  const auto inTile = [&](int(&v)[3]) {
    v[0] = -512 + col(rng), v[1] = 256 + col(rng), v[2] = first ? 0 : height(rng);
    first = false;
  };
  const VoxelCells small = checkAgainstMap(150000, inTile);
  EXPECT_EQ(small.spilledSize(), 0u);
  EXPECT_GT(small.compactSize(), 100000u);

  // Heights up to 40 k voxels from the first: those beyond its range go to the second table.
  std::uniform_int_distribution<int> far(-40000, 40000);
  first = true;
  const VoxelCells wide = checkAgainstMap(100000, [&](int(&v)[3]) {
    v[0] = -512 + col(rng), v[1] = 256 + col(rng), v[2] = first ? 7 : far(rng);
    first = false;
  });
  EXPECT_GT(wide.spilledSize(), 10000u);
  EXPECT_GT(wide.compactSize(), 50000u);
}

TEST(VoxelCells, TheSmallSlotsEndAtTheTileAndHeightRange) {
  VoxelCells cells;
  bool inserted = false;
  uint32_t next = 0;
  const auto add = [&](int x, int y, int z) {
    const int v[3] = {x, y, z};
    return cells.findOrAdd(v, mapping::detail::voxelHash(v), next++, inserted);
  };
  const auto find = [&](int x, int y, int z) {
    const int v[3] = {x, y, z};
    return cells.find(v, mapping::detail::voxelHash(v));
  };
  EXPECT_EQ(find(0, 0, 0), VoxelCells::kFree);  // empty, no origin yet
  add(-1, 255, 7);                              // origin: tile (-1, 0), height 7
  add(-256, 0, 7 - 32768);                      // the tile's corners, the range's ends
  add(-1, 255, 7 + 32767);
  EXPECT_EQ(cells.compactSize(), 3u);
  EXPECT_EQ(cells.spilledSize(), 0u);
  add(-256, 0, 7 - 32769);  // one beyond each end of the height range
  add(-1, 255, 7 + 32768);
  add(0, 255, 7);  // the next tiles in x and y
  add(-1, 256, 7);
  add(-257, 0, 7);
  EXPECT_EQ(cells.compactSize(), 3u);
  EXPECT_EQ(cells.spilledSize(), 5u);
  // Each voxel finds its own cell; the small slots' columns and heights do not alias those of
  // other tiles or of heights 64 k apart.
  EXPECT_EQ(find(-1, 255, 7), 0u);
  EXPECT_EQ(find(-256, 0, 7 - 32768), 1u);
  EXPECT_EQ(find(-1, 255, 7 + 32767), 2u);
  EXPECT_EQ(find(-256, 0, 7 - 32769), 3u);
  EXPECT_EQ(find(-1, 255, 7 + 32768), 4u);
  EXPECT_EQ(find(0, 255, 7), 5u);
  EXPECT_EQ(find(-1, 256, 7), 6u);
  EXPECT_EQ(find(-257, 0, 7), 7u);
  EXPECT_EQ(find(255, 255, 7), VoxelCells::kFree);
  EXPECT_EQ(find(-1, 255, 7 + 65536), VoxelCells::kFree);
  EXPECT_EQ(add(-1, 255, 7), 0u);
  EXPECT_FALSE(inserted);
}
