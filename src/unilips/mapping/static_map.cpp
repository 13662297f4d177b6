#include "unilips/mapping/static_map.hpp"

#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "unilips/core/voxel_hash_map.hpp"

namespace unilips::mapping {
namespace {

struct Cell {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  uint32_t count = 0;
  uint32_t observations = 0;  // distinct scans
  uint32_t last_scan = 0;     // the scan that last added a point (scans come in order)
};

}  // namespace

StaticMap buildStaticMap(const core::ScanSource& scans,
                         const std::vector<std::vector<uint8_t>>& moving,
                         const std::vector<Eigen::Isometry3d>& poses, double voxel_m) {
  if (!(voxel_m > 0)) throw std::invalid_argument("buildStaticMap: voxel_m must be positive");
  if (moving.size() != scans.size() || poses.size() != scans.size())
    throw std::invalid_argument("buildStaticMap: scans, moving flags and poses differ in size");
  const double inv = 1.0 / voxel_m;
  std::unordered_map<core::Voxel, std::size_t, core::VoxelHash> index;
  std::vector<Cell> cells;  // in first-seen order, so the output is deterministic
  for (std::size_t s = 0; s < scans.size(); ++s) {
    const auto scan = scans.scan(s);
    if (!moving[s].empty() && moving[s].size() != scan->size())
      throw std::invalid_argument("buildStaticMap: moving flags differ in size from their scan");
    const Eigen::Isometry3d& T = poses[s];
    for (std::size_t i = 0; i < scan->size(); ++i) {
      if (!moving[s].empty() && moving[s][i]) continue;
      const Eigen::Vector3d p = T * (*scan)[i].cast<double>();
      const core::Voxel v((p * inv).array().floor().cast<int>());
      const auto [it, inserted] = index.try_emplace(v, cells.size());
      if (inserted) cells.emplace_back();
      Cell& c = cells[it->second];
      c.sum += p;
      ++c.count;
      const auto id = static_cast<uint32_t>(s);
      if (c.observations == 0 || c.last_scan != id) {
        ++c.observations;
        c.last_scan = id;
      }
    }
  }
  StaticMap map;
  map.points.reserve(cells.size());
  map.observations.reserve(cells.size());
  for (Cell& c : cells) {
    map.points.push_back((c.sum / c.count).cast<float>());
    map.observations.push_back(c.observations);
  }
  return map;
}

}  // namespace unilips::mapping
