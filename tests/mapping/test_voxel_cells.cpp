// The static map's voxel table: findOrAdd and the read-only find (used to prefetch cells) agree
// with a std::map reference through many growths, negative coordinates included.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <tuple>

#include "unilips/mapping/voxel_cells.hpp"

using namespace unilips;

TEST(VoxelCells, FindAgreesWithFindOrAddThroughGrowth) {
  mapping::detail::VoxelCells cells;
  std::map<std::tuple<int, int, int>, uint32_t> ref;
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> u(-300, 300);
  for (int k = 0; k < 200000; ++k) {
    const int v[3] = {u(rng), u(rng), u(rng) / 30};
    const uint64_t hash = mapping::detail::voxelHash(v);
    const auto it = ref.find({v[0], v[1], v[2]});
    // Before the insertion: find sees exactly the voxels added so far.
    ASSERT_EQ(cells.find(v, hash),
              it == ref.end() ? mapping::detail::VoxelCells::kFree : it->second);
    cells.prefetch(hash);  // a hint only
    bool inserted = false;
    const auto fresh = static_cast<uint32_t>(ref.size());
    const uint32_t cell = cells.findOrAdd(v, hash, fresh, inserted);
    ASSERT_EQ(inserted, it == ref.end());
    if (inserted) {
      ASSERT_EQ(cell, fresh);
      ref[{v[0], v[1], v[2]}] = fresh;
    } else {
      ASSERT_EQ(cell, it->second);
    }
  }
  ASSERT_GT(ref.size(), 100000u);  // the table grew many times over its 1024 slots
  for (const auto& [key, cell] : ref) {
    const int v[3] = {std::get<0>(key), std::get<1>(key), std::get<2>(key)};
    ASSERT_EQ(cells.find(v, mapping::detail::voxelHash(v)), cell);
  }
}
