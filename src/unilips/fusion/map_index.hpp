#pragma once
// Exact nearest / radius search over a fixed set of map points (the static map M of §3.3), on a
// hashed uniform grid: points are sorted by cell, each occupied cell is a slot range in the
// sorted arrays, and an open-addressing hash table finds a cell from its integer coordinates.
// Every query is exact (equal to brute force, ties broken by the smaller point index); the grid
// only decides which points are looked at. Queries are fastest for radii up to about cell_m.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace unilips::fusion {

class MapIndex {
 public:
  // Copies the points. cell_m: grid cell edge, m; pick the query radius used most (0.3 m =
  // the IWU correspondence radius of §3.3). Throws std::invalid_argument when cell_m <= 0, a
  // point is not finite, or a point lies farther than 2^20 - 2 cells from the origin.
  explicit MapIndex(const std::vector<Eigen::Vector3f>& points, float cell_m = 0.3f);

  std::size_t size() const { return original_.size(); }
  float cellSize() const { return cell_m_; }

  // Index of the nearest point within max_dist_m (distance <= max_dist_m), -1 if none;
  // max_dist_m may be +infinity (nearest at any distance). Equal distances: smaller index.
  // distance_sq_out (optional) receives the squared distance, m^2.
  int nearest(const Eigen::Vector3f& p, float max_dist_m, float* distance_sq_out = nullptr) const;
  // All point indices within r_m (distance <= r_m) of p, ascending. `out` is cleared first.
  void radius(const Eigen::Vector3f& p, float r_m, std::vector<int>& out) const;

  // Grid access for batch queries (Algorithm 1 walks cell by cell). Slots index the points in
  // cell order: sortedPoints()[s] is input point sortedToOriginal()[s].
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
  const std::vector<Eigen::Vector3f>& sortedPoints() const { return sorted_; }
  const std::vector<int>& sortedToOriginal() const { return original_; }

 private:
  // Cell index of integer cell coordinates, -1 when the cell is empty or out of range.
  int findCell(int64_t x, int64_t y, int64_t z) const;
  void scanCell(int cell, const Eigen::Vector3f& p, int& best, float& best_d2) const;

  float cell_m_, inv_cell_;
  std::vector<Eigen::Vector3f> sorted_;  // points in cell order
  std::vector<int> original_;            // slot -> input index
  std::vector<uint64_t> cell_key_;       // per cell: packed coordinates, ascending
  std::vector<uint32_t> cell_begin_;     // per cell: first slot; one extra entry = size()
  std::vector<uint64_t> table_key_;      // open addressing, power-of-two size
  std::vector<int> table_cell_;
  uint64_t table_mask_ = 0;
  // Occupied cell bounds (empty index: lo > hi).
  int64_t lo_[3] = {INT64_MAX, INT64_MAX, INT64_MAX}, hi_[3] = {INT64_MIN, INT64_MIN, INT64_MIN};
};

}  // namespace unilips::fusion
