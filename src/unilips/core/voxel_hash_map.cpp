#include "unilips/core/voxel_hash_map.hpp"

#include <sys/mman.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>

namespace unilips::core {

VoxelHashMap::VoxelHashMap(double voxel_size_m, std::size_t max_points_per_voxel)
    : voxel_size_m_(voxel_size_m), max_points_(max_points_per_voxel) {
  if (!(voxel_size_m > 0) || max_points_per_voxel == 0)
    throw std::invalid_argument(
        "VoxelHashMap: the voxel size and points per voxel must be positive");
}

Voxel VoxelHashMap::voxelOf(const Eigen::Vector3f& p) const {
  return Voxel(static_cast<int>(std::floor(p.x() / voxel_size_m_)),
               static_cast<int>(std::floor(p.y() / voxel_size_m_)),
               static_cast<int>(std::floor(p.z() / voxel_size_m_)));
}

void VoxelHashMap::add(const Eigen::Vector3f& p) {
  auto& bucket = map_[voxelOf(p)];
  if (bucket.size() < max_points_) bucket.push_back(p);
}

void VoxelHashMap::add(const std::vector<Eigen::Vector3f>& points) {
  for (const auto& p : points) add(p);
}

void VoxelHashMap::removeFarFrom(const Eigen::Vector3f& origin, double max_distance_m) {
  const double max_sq = max_distance_m * max_distance_m;
  for (auto it = map_.begin(); it != map_.end();) {
    if ((it->second.front() - origin).squaredNorm() > max_sq)
      it = map_.erase(it);
    else
      ++it;
  }
}

std::vector<Eigen::Vector3f> VoxelHashMap::points() const {
  std::vector<Eigen::Vector3f> out;
  out.reserve(map_.size() * max_points_ / 2);
  for (const auto& [voxel, bucket] : map_) out.insert(out.end(), bucket.begin(), bucket.end());
  return out;
}

const std::vector<Eigen::Vector3f>* VoxelHashMap::pointsIn(const Voxel& v) const {
  const auto it = map_.find(v);
  return it == map_.end() ? nullptr : &it->second;
}

bool VoxelHashMap::nearest(const Eigen::Vector3f& q, Eigen::Vector3f& out,
                           double& distance_m) const {
  const Voxel c = voxelOf(q);
  const float size = static_cast<float>(voxel_size_m_);
  // Position of q inside its voxel: a neighbour voxel can only hold a point nearer than the
  // best so far when the gap from q to that voxel is smaller, so most of the 26 are skipped.
  const Eigen::Vector3f local = q - c.cast<float>() * size;
  float best = std::numeric_limits<float>::max();
  auto visit = [&](const Voxel& offset) {
    float gap = 0;
    for (int k = 0; k < 3; ++k) {
      const float g = offset[k] < 0 ? local[k] : (offset[k] > 0 ? size - local[k] : 0.f);
      gap += g * g;
    }
    if (gap >= best) return;
    const auto* bucket = pointsIn(c + offset);
    if (!bucket) return;
    for (const auto& p : *bucket) {
      const float d = (p - q).squaredNorm();
      if (d < best) {
        best = d;
        out = p;
      }
    }
  };
  visit(Voxel(0, 0, 0));
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
        if (dx != 0 || dy != 0 || dz != 0) visit(Voxel(dx, dy, dz));
  if (best == std::numeric_limits<float>::max()) return false;
  distance_m = std::sqrt(best);
  return true;
}

}  // namespace unilips::core

namespace unilips::core {

namespace {
constexpr std::size_t kHuge = std::size_t{1} << 21;  // 2 MB: the x86-64 huge page
}  // namespace

void* allocateHuge(std::size_t bytes) {
  if (bytes < kHuge) return ::operator new(bytes);
  const std::size_t rounded = (bytes + kHuge - 1) & ~(kHuge - 1);
  void* p = std::aligned_alloc(kHuge, rounded);
  if (!p) throw std::bad_alloc();
  madvise(p, rounded, MADV_HUGEPAGE);  // a hint: without THP the pages stay 4 KB
  return p;
}

void freeHuge(void* p, std::size_t bytes) {
  if (bytes < kHuge)
    ::operator delete(p);
  else
    std::free(p);
}

std::vector<Eigen::Vector3f> voxelDownsample(const std::vector<Eigen::Vector3f>& points,
                                             double voxel_m) {
  std::unordered_map<Voxel, std::size_t, VoxelHash> seen;
  seen.reserve(points.size());
  std::vector<Eigen::Vector3f> out;
  out.reserve(points.size() / 4);
  const VoxelHashMap grid(voxel_m);
  for (const auto& p : points)
    if (seen.emplace(grid.voxelOf(p), out.size()).second) out.push_back(p);
  return out;
}

}  // namespace unilips::core
