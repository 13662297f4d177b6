#pragma once
// Exact nearest / radius search over a fixed set of points (the static map M of §3.3, a map
// scored against ground truth), on a
// hashed uniform grid: points are sorted by cell, each occupied cell is a slot range in the
// sorted arrays, and an open-addressing hash table finds a cell from its integer coordinates.
// Every query is exact (equal to brute force, ties broken by the smaller point index); the grid
// only decides which points are looked at. Queries are fastest for radii up to about cell_m.
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace unilips::core {

class MapIndex {
 public:
  // Copies the points. cell_m: grid cell edge, m; pick the query radius used most (0.3 m =
  // the IWU correspondence radius of §3.3). Throws std::invalid_argument when cell_m <= 0, a
  // point is not finite, or a point lies farther than 2^20 - 2 cells from the origin.
  //
  // use: Use::queries builds everything; Use::grid_walk only what the grid access below needs
  // (a caller that walks the cells in order, as Algorithm 1 does): no cell look-up table, whose
  // blocks of 64 cell ranges cost up to 512 bytes a block (hundreds of MB on a long drive), and
  // nearest, radius, nearestTwo and neighbourCells then throw std::logic_error.
  enum class Use { queries, grid_walk };
  explicit MapIndex(const std::vector<Eigen::Vector3f>& points, float cell_m = 0.3f,
                    Use use = Use::queries);

  std::size_t size() const { return packed_.size(); }
  float cellSize() const { return cell_m_; }

  // Index of the nearest point within max_dist_m (distance <= max_dist_m), -1 if none;
  // max_dist_m may be +infinity (nearest at any distance). Equal distances: smaller index.
  // distance_sq_out (optional) receives the squared distance, m^2.
  int nearest(const Eigen::Vector3f& p, float max_dist_m, float* distance_sq_out = nullptr) const;
  // The same answer, for a caller that runs many queries in a row (the points of a scan, in
  // their order): the cursor keeps the last block of cells looked up, which the next query
  // mostly shares, so its table look-up is skipped. One cursor per thread; it may be used with
  // another index (it then starts afresh).
  class Cursor;
  int nearest(const Eigen::Vector3f& p, float max_dist_m, float* distance_sq_out,
              Cursor& cursor) const;
  // All point indices within r_m (distance <= r_m) of p, ascending. `out` is cleared first.
  void radius(const Eigen::Vector3f& p, float r_m, std::vector<int>& out) const;
  // How many points lie within r_m (distance <= r_m) of p, counting stops at max_count (p's
  // own cell first: in a dense neighbourhood that is enough). 0 for a p that is not finite.
  std::size_t countWithin(const Eigen::Vector3f& p, float r_m, std::size_t max_count) const;

  // Two nearest queries in one walk over the cells within r_m of p: the nearest point within
  // r_m (distance <= r_m) of all points, and of the subset flagged in `flags` (one per point,
  // input order, non-zero = in the subset). Each equals nearest(p, r_m) over its set, indices
  // of this index, ties to the smaller index; -1 if none. Squared distances in m^2.
  struct NearestTwo {
    int all = -1, sub = -1;
    float all_d2 = 0.f, sub_d2 = 0.f;
  };
  NearestTwo nearestTwo(const Eigen::Vector3f& p, float r_m,
                        const std::vector<uint8_t>& flags) const;

  // Grid access for batch queries (Algorithm 1 walks cell by cell). Slots index the points in
  // cell order: sortedPoint(s) is input point sortedToOriginal(s).
  std::size_t numCells() const { return cell_key_.size(); }
  std::pair<uint32_t, uint32_t> cellSlots(std::size_t cell) const {
    return {cell_begin_[cell], cell_begin_[cell + 1]};
  }
  // Slot ranges of the (up to 27) occupied cells within one cell of `cell` (itself included).
  void neighbourCells(std::size_t cell, std::vector<std::pair<uint32_t, uint32_t>>& out) const;
  // Packed cell coordinates per cell, ascending: x major, then y, then z. Adding
  // keyOffset(dx, dy, dz) to a key gives the key of the cell (x + dx, y + dy, z + dz), so cells
  // around consecutive cells can be found by merge-walking this array.
  const std::vector<uint64_t>& cellKeys() const { return cell_key_; }
  static int64_t keyOffset(int dx, int dy, int dz);
  // The packed key of the cell holding p on a grid of edge cell_m, m, as an index built with
  // that cell_m keys it (ordered as cellKeys()). Throws std::invalid_argument for a point such
  // an index would refuse (not finite, or outside the grid range).
  static uint64_t cellKeyOf(const Eigen::Vector3f& p, float cell_m);
  Eigen::Map<const Eigen::Vector3f> sortedPoint(std::size_t s) const {
    return Eigen::Map<const Eigen::Vector3f>(&packed_[s].x);
  }
  int sortedToOriginal(std::size_t s) const { return packed_[s].index; }

 private:
  struct Range {
    uint32_t begin, end;  // slots of a cell, empty when begin == end; Range{} is empty
  };
  // Vectors whose resize leaves trivial elements uninitialised: the build writes every element
  // in parallel (a zero-filling resize of the records and the block ranges, 16 and 512 bytes a
  // point and a block, ran on one core, page faults included).
  template <class T>
  struct UninitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
      using other = UninitAllocator<U>;
    };
    UninitAllocator() = default;
    template <class U>
    UninitAllocator(const UninitAllocator<U>&) noexcept {}
    template <class U>
    void construct(U* p) noexcept {
      ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
      ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
  };
  // Slot range of the cell at integer cell coordinates, empty when the cell is empty or out
  // of range.
  // The last block a query looked up (blocked_ only): the cells around a query mostly share it.
  struct BlockMemo {
    uint64_t key = ~uint64_t{0};
    const Range* block = nullptr;  // its 64 ranges; null when the block is empty
  };

 public:
  class Cursor {
    friend class MapIndex;
    const MapIndex* owner_ = nullptr;
    BlockMemo memo_;
  };

 private:
  Range findCell(int64_t x, int64_t y, int64_t z, BlockMemo* memo = nullptr) const;
  // The 64 cell ranges of a block (blocked_ only; key: pack of the block coordinates), null
  // when the block is empty.
  const Range* findBlock(uint64_t block_key) const;
  void requireLookups() const;  // throws std::logic_error for a Use::grid_walk index
  void scanCell(Range cell, const Eigen::Vector3f& p, int& best, float& best_d2) const;
  // The cells of a blocked index within sqrt(best_d2) of p, block by block, nearest block
  // first, each cell scanned while it may hold a better or tied point; c: p's cell, whose 27
  // cells around are skipped when skip_around (nearest() scanned them already). False, having
  // scanned nothing, when the reach spans more than 64 blocks.
  bool scanBlocks(const Eigen::Vector3f& p, const int64_t (&c)[3], bool skip_around, int& best,
                  float& best_d2) const;

  float cell_m_, inv_cell_;
  // The queries read one 16-byte record per slot: the point and its input index.
  struct Packed {
    float x, y, z;
    int32_t index;
    // Squared distance to p, m^2, computed as (point - p).squaredNorm() is.
    float distanceSq(const Eigen::Vector3f& p) const {
      return (Eigen::Map<const Eigen::Vector3f>(&x) - p).squaredNorm();
    }
  };
  std::vector<Packed, UninitAllocator<Packed>> packed_;
  std::vector<uint64_t> cell_key_;    // per cell: packed coordinates, ascending
  std::vector<uint32_t> cell_begin_;  // per cell: first slot; one extra entry = size()
  struct Slot {
    uint64_t key;         // packed cell coordinates, all ones = free
    uint32_t begin, end;  // the cell's slots (16-byte table entries, four per cache line)
  };
  // Open addressing, power-of-two size, over the cells, or (blocked_) over blocks of 4 x 4 x 4
  // cells whose 64 ranges lie side by side in block_cells_: the cells around a query then
  // share one table entry and a few cache lines.
  std::vector<Slot> table_;
  bool blocked_ = false;
  std::vector<Range, UninitAllocator<Range>> block_cells_;
  uint64_t table_mask_ = 0;
  // Occupied cell bounds (empty index: lo > hi).
  int64_t lo_[3] = {INT64_MAX, INT64_MAX, INT64_MAX}, hi_[3] = {INT64_MIN, INT64_MIN, INT64_MIN};
};

}  // namespace unilips::core
