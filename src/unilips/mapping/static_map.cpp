#include "unilips/mapping/static_map.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

// A static point of a scan in the world frame, m, its voxel and the voxel's hash.
struct Placed {
  Eigen::Vector3d p;
  int v[3];
  uint64_t hash;
};

// splitmix64 finaliser of the packed voxel coordinates.
uint64_t voxelHash(const int (&v)[3]) {
  uint64_t k =
      (static_cast<uint64_t>(static_cast<uint32_t>(v[0])) << 32 | static_cast<uint32_t>(v[1])) ^
      static_cast<uint64_t>(static_cast<uint32_t>(v[2])) * 0x9e3779b97f4a7c15ULL;
  k ^= k >> 31;
  k *= 0x7fb5d329728ea185ULL;
  k ^= k >> 27;
  k *= 0x81dadef4bc2dd44dULL;
  return k ^ (k >> 33);
}

// The voxels are split by hash into this many shards, each filled by one task; the shards'
// cells are merged back into first-seen order at the end (any shard count gives the same map).
constexpr uint64_t kShards = 2;
uint64_t shardOf(uint64_t hash) {
  return (hash >> 56) % kShards;
}

// Voxel -> cell index, open addressing with linear probing (power-of-two size, at most half
// full, 16-byte slots): one cache line per look-up where std::unordered_map chases a node.
class VoxelCells {
 public:
  VoxelCells() : slots_(1 << 16), mask_((1 << 16) - 1) {}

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

}  // namespace

StaticMap buildStaticMap(const core::ScanSource& scans,
                         const std::vector<std::vector<uint8_t>>& moving,
                         const std::vector<Eigen::Isometry3d>& poses, double voxel_m) {
  if (!(voxel_m > 0)) throw std::invalid_argument("buildStaticMap: voxel_m must be positive");
  if (moving.size() != scans.size() || poses.size() != scans.size())
    throw std::invalid_argument("buildStaticMap: scans, moving flags and poses differ in size");
  const double inv = 1.0 / voxel_m;
  // Scans are read and moved to the world in parallel, a block at a time; each shard then adds
  // its voxels' points in scan order, point order, so the sums (and centroids) are bit-identical
  // to a single pass.
  std::vector<VoxelCells> index(kShards);
  std::vector<HugeVector<Cell>> cells(kShards);  // per shard, in first-seen order
  constexpr std::size_t kBlock = 8;              // scans in flight (about 5 MB each)
  std::vector<HugeVector<Placed>> placed(kBlock);
  std::vector<uint8_t> bad(kBlock);
  for (std::size_t first = 0; first < scans.size(); first += kBlock) {
    const std::size_t last = std::min(scans.size(), first + kBlock);
    tbb::parallel_for(first, last, [&](std::size_t s) {
      const auto scan = scans.scan(s);
      HugeVector<Placed>& out = placed[s - first];
      out.clear();
      bad[s - first] = !moving[s].empty() && moving[s].size() != scan->size();
      if (bad[s - first]) return;
      const Eigen::Isometry3d& T = poses[s];
      for (std::size_t i = 0; i < scan->size(); ++i) {
        if (!moving[s].empty() && moving[s][i]) continue;
        Placed q;
        q.p = T * (*scan)[i].cast<double>();
        const Eigen::Vector3i v = (q.p * inv).array().floor().cast<int>();
        q.v[0] = v.x(), q.v[1] = v.y(), q.v[2] = v.z();
        q.hash = voxelHash(q.v);
        out.push_back(q);
      }
    });
    for (std::size_t s = first; s < last; ++s)
      if (bad[s - first])
        throw std::invalid_argument("buildStaticMap: moving flags differ in size from their scan");
    tbb::parallel_for(uint64_t{0}, kShards, [&](uint64_t shard) {
      for (std::size_t s = first; s < last; ++s) {
        const auto id = static_cast<uint32_t>(s);
        const HugeVector<Placed>& pts = placed[s - first];
        for (std::size_t j = 0; j < pts.size(); ++j) {
          const Placed& q = pts[j];
          if (shardOf(q.hash) != shard) continue;
          auto& shard_cells = cells[shard];
          bool inserted = false;
          const uint32_t k = index[shard].findOrAdd(
              q.v, q.hash, static_cast<uint32_t>(shard_cells.size()), inserted);
          if (inserted) {
            shard_cells.emplace_back();
            shard_cells.back().first_seen = uint64_t{id} << 32 | j;
          }
          Cell& c = shard_cells[k];
          c.sum += q.p;
          ++c.count;
          if (c.observations == 0 || c.last_scan != id) {
            ++c.observations;
            c.last_scan = id;
          }
        }
      }
    });
  }
  // Merge the shards by first sighting.
  std::size_t total = 0;
  for (const auto& c : cells) total += c.size();
  StaticMap map;
  map.points.reserve(total);
  map.observations.reserve(total);
  std::vector<std::size_t> next(kShards, 0);
  for (std::size_t k = 0; k < total; ++k) {
    uint64_t best = 0;
    for (uint64_t t = 1; t < kShards; ++t)
      if (next[t] < cells[t].size() &&
          (next[best] >= cells[best].size() ||
           cells[t][next[t]].first_seen < cells[best][next[best]].first_seen))
        best = t;
    const Cell& c = cells[best][next[best]++];
    map.points.push_back((c.sum / c.count).cast<float>());
    map.observations.push_back(c.observations);
  }
  return map;
}

}  // namespace unilips::mapping
