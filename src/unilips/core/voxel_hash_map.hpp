#pragma once
// Sparse voxel grid: points bucketed by integer voxel coordinates, at most
// max_points_per_voxel kept per voxel (first come, first kept).
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <unordered_map>  // VoxelHash serves std::unordered_map users elsewhere
#include <vector>

namespace unilips::core {

using Voxel = Eigen::Vector3i;

struct VoxelHash {
  std::size_t operator()(const Voxel& v) const {
    // Spatial hash of Teschner et al. (2003).
    const auto x = static_cast<uint32_t>(v.x()), y = static_cast<uint32_t>(v.y()),
               z = static_cast<uint32_t>(v.z());
    return static_cast<std::size_t>((x * 73856093u) ^ (y * 19349669u) ^ (z * 83492791u));
  }
};

// Open addressing with linear probing on a power-of-two table kept at most half full, the
// full voxel coordinates as key (no packing, so no two voxels can share a key): a look-up costs
// one cache line of the table and one of the voxel's points, where std::unordered_map chased a
// bucket, a node and then the points (nearest() is the hot loop of the ICP). Iteration order
// (points()) is the table's, which no result depends on; the points of a voxel keep their
// insertion order, so nearest() breaks ties as before.
class VoxelHashMap {
 public:
  // Throws std::invalid_argument unless voxel_size_m > 0 and max_points_per_voxel > 0.
  explicit VoxelHashMap(double voxel_size_m, std::size_t max_points_per_voxel = 20);

  Voxel voxelOf(const Eigen::Vector3f& p) const;
  void add(const std::vector<Eigen::Vector3f>& points);
  void add(const Eigen::Vector3f& p);
  void clear();
  // Drops voxels whose first point is farther than max_distance_m from origin.
  void removeFarFrom(const Eigen::Vector3f& origin, double max_distance_m);

  std::size_t numVoxels() const { return size_; }
  std::vector<Eigen::Vector3f> points() const;
  // The points of voxel v, in insertion order; empty when v holds none.
  std::span<const Eigen::Vector3f> pointsIn(const Voxel& v) const;
  // Nearest stored point within the 27 voxels around q; returns false when none.
  bool nearest(const Eigen::Vector3f& q, Eigen::Vector3f& out, double& distance_m) const;
  // What a search has looked up of the 27 voxels around one query's voxel: where each voxel's
  // points are, or that it holds none. Valid while the map is unchanged.
  struct NeighbourMemo {
    Voxel centre = Voxel::Zero();
    bool valid = false;
    std::array<uint64_t, 27> span{};  // 0: not looked up; else (size << 48) | address
  };
  // nearest(q, out, distance_m), the same answer, with the voxels' look-ups kept in memo: a
  // later query in the same voxel (the next ICP iteration's, after a small move) reads them
  // there instead of probing the table. A memo of another voxel is started afresh.
  bool nearest(const Eigen::Vector3f& q, NeighbourMemo& memo, Eigen::Vector3f& out,
               double& distance_m) const;
  // A hint that nearest(q) comes soon: the table slot of q's voxel is fetched into the cache.
  void prefetch(const Eigen::Vector3f& q) const;
  double voxelSize() const { return voxel_size_m_; }

 private:
  struct Slot {
    Voxel key = Voxel::Zero();
    std::vector<Eigen::Vector3f> points;  // empty = free slot (a stored voxel holds >= 1)
  };
  std::size_t home(const Voxel& v) const;
  // nearest() with the points of neighbour k = 9 (dx + 1) + 3 (dy + 1) + dz + 1 of c from
  // pointsOf(k, v).
  template <class PointsOf>
  bool search(const Eigen::Vector3f& q, const Voxel& c, const PointsOf& pointsOf,
              Eigen::Vector3f& out, double& distance_m) const;
  Slot& slotFor(const Voxel& v);  // the voxel's slot, a free one taken when absent
  void erase(std::size_t slot);
  void grow();

  double voxel_size_m_;
  std::size_t max_points_;
  std::vector<Slot> slots_;
  std::size_t size_ = 0;
  std::size_t mask_ = 0;
};

}  // namespace unilips::core

namespace unilips::core {

// Allocator for the big voxel arrays that are read at random (hash tables and cells of the
// static map): blocks of 2 MB and more are mappings of their own, 2 MB aligned and advised onto
// transparent huge pages (madvise), so a random access costs no TLB miss and a first touch one
// page fault per 2 MB instead of per 4 KB (both are dear on virtual machines), and a freed block
// goes back to the system at once (glibc's arenas kept the blocks a growing array left behind).
// Smaller blocks come from operator new. Stateless: any two compare equal.
void* allocateHuge(std::size_t bytes);
void freeHuge(void* p, std::size_t bytes);

template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}  // NOLINT: implicit, as allocators are
  T* allocate(std::size_t n) { return static_cast<T*>(allocateHuge(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) { freeHuge(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const {
    return false;
  }
};

template <class T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

// One point per voxel of size voxel_m (the first one met), in input order.
std::vector<Eigen::Vector3f> voxelDownsample(const std::vector<Eigen::Vector3f>& points,
                                             double voxel_m);
// The indices of those points: the first point met in each voxel, increasing.
std::vector<std::size_t> firstInVoxel(const std::vector<Eigen::Vector3f>& points, double voxel_m);

}  // namespace unilips::core
