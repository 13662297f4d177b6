#include "unilips/mapping/static_map.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <queue>
#include <stdexcept>
#include <unordered_map>

#include "unilips/core/voxel_hash_map.hpp"
#include "unilips/mapping/voxel_cells.hpp"

namespace unilips::mapping {
namespace {

using core::HugeVector;

struct Cell {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  uint64_t first_seen = 0;  // scan << 32 | static point of the scan that created the voxel
  uint32_t count = 0;
  uint32_t observations = 0;  // distinct scans
  uint32_t last_scan = 0;     // the scan that last added a point (scans come in order)
};

// A static point of a scan in the world frame, m, its voxel, the voxel's hash, and its index
// among the static points of its scan (first sightings are ordered by it).
struct Placed {
  Eigen::Vector3d p;
  int v[3];
  uint32_t j;
  uint64_t hash;
};

// The map is built in square tiles of kTileVoxels x kTileVoxels voxels on the x-y plane (25.6 m
// at 0.1 m voxels); a tile no later scan reaches is finished: its points leave the hash tables.
constexpr int64_t kTileVoxels = 256;
int64_t tileOf(const int (&v)[3]) {
  const auto floorDiv = [](int64_t a) {
    return a >= 0 ? a / kTileVoxels : -((-a + kTileVoxels - 1) / kTileVoxels);
  };
  return floorDiv(v[0]) * (int64_t{1} << 32) + (floorDiv(v[1]) + (int64_t{1} << 31));
}

// The voxels are split by hash into this many shards, each filled by one task; the finished
// cells are merged back into first-seen order at the end (any shard count gives the same map).
constexpr uint64_t kShards = 2;
uint64_t shardOf(uint64_t hash) {
  return (hash >> 56) % kShards;
}

// A finished voxel: its point, its observation count and when it was first seen.
struct Finished {
  uint64_t first_seen;
  Eigen::Vector3f point;
  uint32_t observations;
};

// A run of finished voxels in first-seen order.
struct List {
  Finished* begin;
  Finished* end;
  std::size_t size() const { return static_cast<std::size_t>(end - begin); }
  const Finished& operator[](std::size_t k) const { return begin[k]; }
};

// The part of one tile in one shard while scans may still reach it.
struct TilePart {
  detail::VoxelCells index;
  HugeVector<Cell> cells;  // in first-seen order
  uint32_t last_scan = 0;  // the last scan with a static point in the tile
};

// A scan's static points placed in the world, one list per shard (each in point order).
using ShardedPoints = std::array<HugeVector<Placed>, kShards>;

// The tiles each scan's static points fall in (sorted, unique), and the scans' points placed
// in the world; `placed` may be null (then only the tiles are found).
void placeScan(const core::ScanPoints& scan, const std::vector<uint8_t>& moving,
               const Eigen::Isometry3d& T, double inv, ShardedPoints* placed,
               std::vector<int64_t>& tiles) {
  tiles.clear();
  if (placed)
    for (auto& shard : *placed) {
      shard.clear();
      // Room for the scan at once: one block of 2 MB pages (HugeVector) instead of a doubling
      // run through 4 KB pages, each a page fault at first touch.
      const std::size_t room = scan.size() / kShards + scan.size() / 16;
      if (shard.capacity() < room) shard.reserve(room);
    }
  int64_t last_tile = 0;
  uint32_t j = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!moving.empty() && moving[i]) continue;
    Placed q;
    q.p = T * scan[i].cast<double>();
    const Eigen::Vector3i v = (q.p * inv).array().floor().cast<int>();
    q.v[0] = v.x(), q.v[1] = v.y(), q.v[2] = v.z();
    const int64_t tile = tileOf(q.v);
    if (tiles.empty() || tile != last_tile) tiles.push_back(last_tile = tile);
    if (!placed) continue;
    q.j = j++;
    q.hash = detail::voxelHash(q.v);
    (*placed)[shardOf(q.hash)].push_back(q);
  }
  std::sort(tiles.begin(), tiles.end());
  tiles.erase(std::unique(tiles.begin(), tiles.end()), tiles.end());
}

// One shard's open tile parts; `at` returns the part of a tile (created on first use), cached
// while consecutive points stay in one tile.
struct OpenParts {
  std::unordered_map<int64_t, TilePart> parts;  // node-based: parts stay put as tiles are added
  const std::unordered_map<int64_t, uint32_t>* last_scan = nullptr;

  struct Cursor {
    int64_t key = 0;
    TilePart* part = nullptr;
  };
  TilePart& at(Cursor& c, const Placed& q) {
    const int64_t key = tileOf(q.v);
    if (!c.part || c.key != key) {
      c.key = key;
      c.part = &parts[key];
      c.part->last_scan = last_scan->at(key);
    }
    return *c.part;
  }
};

// Adds one scan's points of one shard to their cells, in point order (so the sums are those of
// a single pass). The slot of the point kSlotAhead ahead and the cell of the point kCellAhead
// ahead are prefetched: the look-ups miss the cache, and the misses of a few points in a row
// then overlap (about half the time of waiting for each in turn).
void addPoints(const HugeVector<Placed>& pts, uint32_t scan_id, OpenParts& open) {
  constexpr std::size_t kSlotAhead = 16, kCellAhead = 8;
  OpenParts::Cursor here, slot_ahead, cell_ahead;
  for (std::size_t j = 0; j < pts.size(); ++j) {
    if (j + kSlotAhead < pts.size()) {
      const Placed& f = pts[j + kSlotAhead];
      open.at(slot_ahead, f).index.prefetch(f.hash);
    }
    if (j + kCellAhead < pts.size()) {
      const Placed& f = pts[j + kCellAhead];
      const TilePart& part = open.at(cell_ahead, f);
      const uint32_t k = part.index.find(f.v, f.hash);
      if (k != detail::VoxelCells::kFree) {
        const char* cell = reinterpret_cast<const char*>(&part.cells[k]);
        __builtin_prefetch(cell);
        __builtin_prefetch(cell + sizeof(Cell) - 1);
      }
    }
    const Placed& q = pts[j];
    TilePart& tile = open.at(here, q);
    bool inserted = false;
    const uint32_t k =
        tile.index.findOrAdd(q.v, q.hash, static_cast<uint32_t>(tile.cells.size()), inserted);
    if (inserted) {
      tile.cells.emplace_back();
      tile.cells.back().first_seen = uint64_t{scan_id} << 32 | q.j;
    }
    Cell& c = tile.cells[k];
    c.sum += q.p;
    ++c.count;
    if (c.observations == 0 || c.last_scan != scan_id) {
      ++c.observations;
      c.last_scan = scan_id;
    }
  }
}

}  // namespace

StaticMap buildStaticMap(const core::ScanSource& scans, const core::ScanFlags& moving,
                         const std::vector<Eigen::Isometry3d>& poses, double voxel_m) {
  if (!(voxel_m > 0)) throw std::invalid_argument("buildStaticMap: voxel_m must be positive");
  if (moving.size() != scans.size() || poses.size() != scans.size())
    throw std::invalid_argument("buildStaticMap: scans, moving flags and poses differ in size");
  const double inv = 1.0 / voxel_m;
  const std::size_t n = scans.size();

  // Pass 1: the last scan to reach each tile (a scan read and placed once more, the tiles only).
  std::unordered_map<int64_t, uint32_t> last_scan;
  {
    std::vector<std::vector<int64_t>> tiles(n);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t s) {
      const auto scan = scans.scan(s);
      if (moving.count(s) != 0 && moving.count(s) != scan->size()) return;  // pass 2 throws
      placeScan(*scan, moving[s], poses[s], inv, nullptr, tiles[s]);
    });
    for (std::size_t s = 0; s < n; ++s)
      for (int64_t t : tiles[s]) last_scan[t] = static_cast<uint32_t>(s);
  }

  // Pass 2: scans read and moved to the world in parallel, a block at a time; each shard then
  // adds its voxels' points in scan order, point order, so the sums (and centroids) are
  // bit-identical to a single pass. After each block the tiles no later scan reaches leave the
  // tables as finished points, each tile part in first-seen order.
  std::vector<OpenParts> open(kShards);
  for (auto& o : open) o.last_scan = &last_scan;
  // The finished voxels of each shard, part after part, in chunks of 2 MB pages that are never
  // reallocated (a vector per part took 4 KB pages, each a page fault; one growing vector would
  // hold two copies while it grows), and the sorted runs they form (a part, or the piece of it
  // in one chunk).
  constexpr std::size_t kChunk = (std::size_t{4} << 20) / sizeof(Finished);
  std::vector<std::vector<HugeVector<Finished>>> chunks(kShards);
  std::vector<std::vector<List>> runs(kShards);
  const auto finish = [&](uint64_t shard, std::size_t next_scan) {
    auto& parts = open[shard].parts;
    for (auto it = parts.begin(); it != parts.end();) {
      if (it->second.last_scan >= next_scan) {
        ++it;
        continue;
      }
      const auto& cells = it->second.cells;
      for (std::size_t k = 0; k < cells.size();) {
        if (chunks[shard].empty() || chunks[shard].back().size() == kChunk) {
          chunks[shard].emplace_back();
          chunks[shard].back().reserve(kChunk);
        }
        HugeVector<Finished>& chunk = chunks[shard].back();
        Finished* begin = chunk.data() + chunk.size();
        for (; k < cells.size() && chunk.size() < kChunk; ++k) {
          const Cell& c = cells[k];
          chunk.push_back({c.first_seen, (c.sum / c.count).cast<float>(), c.observations});
        }
        runs[shard].push_back({begin, chunk.data() + chunk.size()});
      }
      it = parts.erase(it);
    }
  };
  constexpr std::size_t kBlock = 8;  // scans in flight (about 5 MB each)
  std::vector<ShardedPoints> placed(kBlock);
  std::vector<std::vector<int64_t>> no_tiles(kBlock);
  std::vector<uint8_t> bad(kBlock);
  for (std::size_t first = 0; first < n; first += kBlock) {
    const std::size_t last = std::min(n, first + kBlock);
    tbb::parallel_for(first, last, [&](std::size_t s) {
      const auto scan = scans.scan(s);
      bad[s - first] = moving.count(s) != 0 && moving.count(s) != scan->size();
      if (bad[s - first]) return;
      placeScan(*scan, moving[s], poses[s], inv, &placed[s - first], no_tiles[s - first]);
    });
    for (std::size_t s = first; s < last; ++s)
      if (bad[s - first])
        throw std::invalid_argument("buildStaticMap: moving flags differ in size from their scan");
    tbb::parallel_for(uint64_t{0}, kShards, [&](uint64_t shard) {
      for (std::size_t s = first; s < last; ++s)
        addPoints(placed[s - first][shard], static_cast<uint32_t>(s), open[shard]);
      finish(shard, last);
    });
  }

  // Merge the finished tile parts by first sighting (each part is in first-seen order), in
  // parallel over ranges of first scans: a range's voxels take consecutive places in the map.
  std::vector<List> lists;
  for (const auto& shard : runs) lists.insert(lists.end(), shard.begin(), shard.end());
  constexpr std::size_t kRanges = 16;
  // from[r][l]: the first entry of list l first seen in scan range r or later.
  std::vector<std::vector<std::size_t>> from(kRanges + 1, std::vector<std::size_t>(lists.size()));
  std::vector<std::size_t> offset(kRanges + 1, 0);  // of each range in the map
  for (std::size_t r = 0; r <= kRanges; ++r) {
    const uint64_t key = static_cast<uint64_t>(n * r / kRanges) << 32;
    for (std::size_t l = 0; l < lists.size(); ++l) {
      const List& list = lists[l];
      from[r][l] =
          r == kRanges
              ? list.size()
              : static_cast<std::size_t>(std::lower_bound(list.begin, list.end, key,
                                                          [](const Finished& f, uint64_t k) {
                                                            return f.first_seen < k;
                                                          }) -
                                         list.begin);
      if (r > 0) offset[r] += from[r][l] - from[r - 1][l];
    }
    if (r > 0) offset[r] += offset[r - 1];
  }
  // Each voxel's place is found first (kept in its first_seen, read no more once it is taken),
  // then the voxels are moved there chunk by chunk, each chunk freed once moved: the map and
  // every finished voxel are not held at once (131 + 197 MB at 8 M voxels).
  tbb::parallel_for(std::size_t{0}, kRanges, [&](std::size_t r) {
    using Head = std::pair<uint64_t, std::size_t>;  // (first_seen, list)
    std::priority_queue<Head, std::vector<Head>, std::greater<>> heads;
    std::vector<std::size_t> next = from[r];
    for (std::size_t l = 0; l < lists.size(); ++l)
      if (next[l] < from[r + 1][l]) heads.emplace(lists[l][next[l]].first_seen, l);
    for (std::size_t out = offset[r]; !heads.empty(); ++out) {
      const std::size_t l = heads.top().second;
      heads.pop();
      lists[l].begin[next[l]++].first_seen = out;  // the key was read when it was pushed
      if (next[l] < from[r + 1][l]) heads.emplace(lists[l][next[l]].first_seen, l);
    }
  });
  StaticMap map;
  map.points.resize(offset[kRanges]);  // not written here: its pages come as they are filled
  map.observations.resize(offset[kRanges]);
  std::vector<HugeVector<Finished>*> all_chunks;
  for (auto& shard : chunks)
    for (auto& chunk : shard) all_chunks.push_back(&chunk);
  tbb::parallel_for(std::size_t{0}, all_chunks.size(), [&](std::size_t c) {
    HugeVector<Finished>& chunk = *all_chunks[c];
    for (const Finished& f : chunk) {
      map.points[f.first_seen] = f.point;
      map.observations[f.first_seen] = f.observations;
    }
    HugeVector<Finished>().swap(chunk);  // unmapped at once (core::allocateHuge)
  });
  return map;
}

}  // namespace unilips::mapping
