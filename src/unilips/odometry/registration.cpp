#include "unilips/odometry/registration.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <limits>

#include "unilips/core/se3.hpp"

namespace unilips::odometry {
namespace {

struct NormalEquations {
  Eigen::Matrix<double, 6, 6> JTJ = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> JTr = Eigen::Matrix<double, 6, 1>::Zero();
  std::size_t n = 0;
  NormalEquations& operator+=(const NormalEquations& o) {
    JTJ += o.JTJ;
    JTr += o.JTr;
    n += o.n;
    return *this;
  }
};

// One linearisation: residual r = T p - q, Jacobian [I, -[T p]x] w.r.t. a left perturbation,
// weighted by the Geman-McClure kernel w = k^2 / (k + r^2)^2 (scaled form).
// memo[i]: source point i's look-ups of the voxels around it, kept from iteration to iteration
// (the map does not change during an alignment).
NormalEquations linearise(const std::vector<Eigen::Vector3f>& source, const core::VoxelHashMap& map,
                          const Eigen::Isometry3d& T, double max_dist, double kernel,
                          const std::vector<uint8_t>* on_ground,
                          std::vector<core::VoxelHashMap::NeighbourMemo>& memo) {
  const double k2 = kernel * kernel;
  const Eigen::Vector3d up = T.rotation().col(2);
  // Deterministic reduce: the same chunks summed in the same order on every run, so a log gives
  // bit-identical poses run after run (resumed runs match uninterrupted ones).
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, source.size(), 1024), NormalEquations{},
      [&](const tbb::blocked_range<std::size_t>& r, NormalEquations acc) {
        constexpr std::size_t kAhead = 8;  // the slot look-ups miss the cache: overlap them
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          if (i + kAhead < r.end() && !memo[i + kAhead].valid)  // later: the memo has them
            map.prefetch((T * source[i + kAhead].cast<double>()).cast<float>());
          const Eigen::Vector3d p = T * source[i].cast<double>();
          Eigen::Vector3f q;
          double d = 0;
          if (!map.nearest(p.cast<float>(), memo[i], q, d) || d > max_dist) continue;
          Eigen::Vector3d res = p - q.cast<double>();
          Eigen::Matrix<double, 3, 6> J;
          J.leftCols<3>().setIdentity();
          J.rightCols<3>() = -core::hat(p);
          if (on_ground && (*on_ground)[i]) {  // point-to-plane along the sensor's up axis
            res = up * up.dot(res);
            J = up * (up.transpose() * J);
          }
          const double w = k2 / ((kernel + res.squaredNorm()) * (kernel + res.squaredNorm()));
          acc.JTJ.noalias() += w * J.transpose() * J;
          acc.JTr.noalias() += w * J.transpose() * res;
          ++acc.n;
        }
        return acc;
      },
      [](NormalEquations a, const NormalEquations& b) { return a += b; });
}

}  // namespace

double groundHeight(const std::vector<Eigen::Vector3f>& pts) {
  constexpr double kBin = 0.1, kLow = -4.0;
  std::vector<int> hist(40, 0);
  for (const auto& p : pts) {
    const float r2 = p.x() * p.x() + p.y() * p.y();
    if (r2 < 16.f || r2 > 400.f || p.z() >= 0.f || p.z() < kLow) continue;
    ++hist[static_cast<std::size_t>((p.z() - kLow) / kBin)];
  }
  const auto best = std::max_element(hist.begin(), hist.end());
  if (*best < 50) return std::numeric_limits<double>::quiet_NaN();
  return kLow + (static_cast<double>(best - hist.begin()) + 0.5) * kBin;
}

IcpResult alignPointToPoint(const std::vector<Eigen::Vector3f>& source,
                            const core::VoxelHashMap& map, const Eigen::Isometry3d& initial,
                            double max_correspondence_m, double kernel_m, const IcpConfig& config,
                            const std::vector<uint8_t>* on_ground) {
  IcpResult result;
  result.T_map_scan = initial;
  if (source.empty() || map.numVoxels() == 0) return result;
  std::vector<core::VoxelHashMap::NeighbourMemo> memo(source.size());
  for (int it = 0; it < config.max_iterations; ++it) {
    const NormalEquations ne =
        linearise(source, map, result.T_map_scan, max_correspondence_m, kernel_m, on_ground, memo);
    result.correspondences = ne.n;
    result.iterations = it + 1;
    if (ne.n < 6) break;
    const core::Vector6d dx = ne.JTJ.ldlt().solve(-ne.JTr);
    result.T_map_scan = core::expSE3(dx) * result.T_map_scan;
    if (dx.norm() < config.convergence_m) break;
  }
  return result;
}

}  // namespace unilips::odometry
