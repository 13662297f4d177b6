#include "unilips/mapping/static_map.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <stdexcept>
#include <unordered_map>

#include "unilips/core/hash.hpp"
#include "unilips/core/voxel_hash_map.hpp"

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

// A static point of a scan in the world frame, m, its voxel, the voxel's hash and its tile.
struct Placed {
  Eigen::Vector3d p;
  int v[3];
  uint64_t hash;
  int64_t tile;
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

// splitmix64 finaliser of the packed voxel coordinates.
uint64_t voxelHash(const int (&v)[3]) {
  return core::mixBits(
      (static_cast<uint64_t>(static_cast<uint32_t>(v[0])) << 32 | static_cast<uint32_t>(v[1])) ^
      static_cast<uint64_t>(static_cast<uint32_t>(v[2])) * 0x9e3779b97f4a7c15ULL);
}

// The voxels are split by hash into this many shards, each filled by one task; the finished
// cells are merged back into first-seen order at the end (any shard count gives the same map).
constexpr uint64_t kShards = 2;
uint64_t shardOf(uint64_t hash) {
  return (hash >> 56) % kShards;
}

// Voxel -> cell index, open addressing with linear probing (power-of-two size, at most half
// full, 16-byte slots): one cache line per look-up where std::unordered_map chases a node.
class VoxelCells {
 public:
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

 private:
  static constexpr uint32_t kFree = ~uint32_t{0};
  struct Slot {
    int v[3] = {0, 0, 0};
    uint32_t cell = kFree;
  };
  void grow() {
    HugeVector<Slot> old(2 * slots_.size());
    old.swap(slots_);
    mask_ = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.cell == kFree) continue;
      uint64_t h = voxelHash(s.v) & mask_;
      while (slots_[h].cell != kFree) h = (h + 1) & mask_;
      slots_[h] = s;
    }
  }
  HugeVector<Slot> slots_;
  std::size_t size_ = 0;
  uint64_t mask_;
};

// A finished voxel: its point, its observation count and when it was first seen.
struct Finished {
  uint64_t first_seen;
  Eigen::Vector3f point;
  uint32_t observations;
};

// The part of one tile in one shard while scans may still reach it.
struct TilePart {
  VoxelCells index;
  HugeVector<Cell> cells;  // in first-seen order
  uint32_t last_scan = 0;  // the last scan with a static point in the tile
};

// The tiles each scan's static points fall in (sorted, unique), and the scans' points placed
// in the world; `placed` may be null (then only the tiles are found).
void placeScan(const core::ScanPoints& scan, const std::vector<uint8_t>& moving,
               const Eigen::Isometry3d& T, double inv, HugeVector<Placed>* placed,
               std::vector<int64_t>& tiles) {
  tiles.clear();
  int64_t last_tile = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!moving.empty() && moving[i]) continue;
    Placed q;
    q.p = T * scan[i].cast<double>();
    const Eigen::Vector3i v = (q.p * inv).array().floor().cast<int>();
    q.v[0] = v.x(), q.v[1] = v.y(), q.v[2] = v.z();
    q.tile = tileOf(q.v);
    if (tiles.empty() || q.tile != last_tile) tiles.push_back(last_tile = q.tile);
    if (!placed) continue;
    q.hash = voxelHash(q.v);
    placed->push_back(q);
  }
  std::sort(tiles.begin(), tiles.end());
  tiles.erase(std::unique(tiles.begin(), tiles.end()), tiles.end());
}

}  // namespace

StaticMap buildStaticMap(const core::ScanSource& scans,
                         const std::vector<std::vector<uint8_t>>& moving,
                         const std::vector<Eigen::Isometry3d>& poses, double voxel_m) {
  if (!(voxel_m > 0)) throw std::invalid_argument("buildStaticMap: voxel_m must be positive");
  if (moving.size() != scans.size() || poses.size() != scans.size())
    throw std::invalid_argument("buildStaticMap: scans, moving flags and poses differ in size");
  const double inv = 1.0 / voxel_m;
  const std::size_t n = scans.size();
  const auto badFlags = [&](std::size_t s, const core::ScanPoints& scan) {
    if (!moving[s].empty() && moving[s].size() != scan.size())
      throw std::invalid_argument("buildStaticMap: moving flags differ in size from their scan");
  };

  // Pass 1: the last scan to reach each tile (a scan read and placed once more, the tiles only).
  std::unordered_map<int64_t, uint32_t> last_scan;
  {
    std::vector<std::vector<int64_t>> tiles(n);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t s) {
      const auto scan = scans.scan(s);
      if (!moving[s].empty() && moving[s].size() != scan->size()) return;  // pass 2 throws
      placeScan(*scan, moving[s], poses[s], inv, nullptr, tiles[s]);
    });
    for (std::size_t s = 0; s < n; ++s)
      for (int64_t t : tiles[s]) last_scan[t] = static_cast<uint32_t>(s);
  }

  // Pass 2: scans read and moved to the world in parallel, a block at a time; each shard then
  // adds its voxels' points in scan order, point order, so the sums (and centroids) are
  // bit-identical to a single pass. After each block the tiles no later scan reaches leave the
  // tables as finished points, each tile part in first-seen order.
  std::vector<std::unordered_map<int64_t, TilePart>> parts(kShards);
  std::vector<std::vector<std::vector<Finished>>> finished(kShards);
  const auto finish = [&](uint64_t shard, std::size_t next_scan) {
    auto& open = parts[shard];
    for (auto it = open.begin(); it != open.end();) {
      if (it->second.last_scan >= next_scan) {
        ++it;
        continue;
      }
      std::vector<Finished> done;
      done.reserve(it->second.cells.size());
      for (const Cell& c : it->second.cells)
        done.push_back({c.first_seen, (c.sum / c.count).cast<float>(), c.observations});
      finished[shard].push_back(std::move(done));
      it = open.erase(it);
    }
  };
  constexpr std::size_t kBlock = 8;  // scans in flight (about 5 MB each)
  std::vector<HugeVector<Placed>> placed(kBlock);
  std::vector<std::vector<int64_t>> no_tiles(kBlock);
  for (std::size_t first = 0; first < n; first += kBlock) {
    const std::size_t last = std::min(n, first + kBlock);
    tbb::parallel_for(first, last, [&](std::size_t s) {
      const auto scan = scans.scan(s);
      placed[s - first].clear();
      if (!moving[s].empty() && moving[s].size() != scan->size()) return;
      placeScan(*scan, moving[s], poses[s], inv, &placed[s - first], no_tiles[s - first]);
    });
    for (std::size_t s = first; s < last; ++s) badFlags(s, *scans.scan(s));
    tbb::parallel_for(uint64_t{0}, kShards, [&](uint64_t shard) {
      int64_t tile_key = 0;
      TilePart* tile = nullptr;
      for (std::size_t s = first; s < last; ++s) {
        const auto id = static_cast<uint32_t>(s);
        const HugeVector<Placed>& pts = placed[s - first];
        for (std::size_t j = 0; j < pts.size(); ++j) {
          const Placed& q = pts[j];
          if (shardOf(q.hash) != shard) continue;
          if (!tile || q.tile != tile_key) {
            tile_key = q.tile;
            tile = &parts[shard][tile_key];  // node-based: stays valid as tiles are added
            tile->last_scan = last_scan.at(tile_key);
          }
          bool inserted = false;
          const uint32_t k = tile->index.findOrAdd(
              q.v, q.hash, static_cast<uint32_t>(tile->cells.size()), inserted);
          if (inserted) {
            tile->cells.emplace_back();
            tile->cells.back().first_seen = uint64_t{id} << 32 | j;
          }
          Cell& c = tile->cells[k];
          c.sum += q.p;
          ++c.count;
          if (c.observations == 0 || c.last_scan != id) {
            ++c.observations;
            c.last_scan = id;
          }
        }
      }
      finish(shard, last);
    });
  }

  // Merge the finished tile parts by first sighting (each part is in first-seen order).
  std::vector<const std::vector<Finished>*> lists;
  for (const auto& shard : finished)
    for (const auto& part : shard) lists.push_back(&part);
  std::size_t total = 0;
  for (const auto* l : lists) total += l->size();
  using Head = std::pair<uint64_t, std::size_t>;  // (first_seen, list)
  std::priority_queue<Head, std::vector<Head>, std::greater<>> heads;
  std::vector<std::size_t> next(lists.size(), 0);
  for (std::size_t l = 0; l < lists.size(); ++l)
    if (!lists[l]->empty()) heads.emplace(lists[l]->front().first_seen, l);
  StaticMap map;
  map.points.reserve(total);
  map.observations.reserve(total);
  while (!heads.empty()) {
    const std::size_t l = heads.top().second;
    heads.pop();
    const Finished& f = (*lists[l])[next[l]++];
    map.points.push_back(f.point);
    map.observations.push_back(f.observations);
    if (next[l] < lists[l]->size()) heads.emplace((*lists[l])[next[l]].first_seen, l);
  }
  return map;
}

}  // namespace unilips::mapping
