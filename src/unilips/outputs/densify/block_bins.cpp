#include "unilips/outputs/densify/block_bins.hpp"

#include <algorithm>
#include <cmath>

namespace unilips::densify::detail {
namespace {

// Angle by which a span is widened on every side, rad, times 1 + d/h for the points' rounding.
// binOf's atan2 is off by less than 1.2e-5 rad, and so is each of the span's own (the same
// approxAtan2); the float arithmetic and the float sensor-frame points (relative error ~6e-8)
// add less than 1e-6 rad times d/h.
constexpr double kAngleMargin = 1e-4;

}  // namespace

Reach boxReach(const Eigen::Vector3d& c, double radius_m, const Eigen::Vector3d& half_extent_m,
               const Eigen::Matrix3d& R_world_lidar) {
  // A box's half width along a sensor-frame unit direction u: its half sides dotted with the
  // absolute value of u in world axes.
  const auto width = [&](const Eigen::Vector3d& u) {
    return (R_world_lidar * u).cwiseAbs().dot(half_extent_m);
  };
  Reach r;
  r.radius_m = radius_m;
  r.z_half_m = width(Eigen::Vector3d::UnitZ());
  const double h = std::hypot(c.x(), c.y());
  if (h > 0) {
    const Eigen::Vector3d along(c.x() / h, c.y() / h, 0);
    r.along_m = width(along);
    r.across_m = width(Eigen::Vector3d(-along.y(), along.x(), 0));
  } else {
    r.along_m = r.across_m = radius_m;
  }
  return r;
}

BinSpan reachedBins(const BinGrid& grid, const Eigen::Vector3d& c, const Reach& reach) {
  // Cheap bounds instead of libm's functions (this runs for every block near the sensor, tens
  // of thousands per frame): approxAtan2 (within the margin), and asin(x) <= x / sqrt(1 - x^2).
  const auto atan2f = [](double y, double x) {
    return static_cast<double>(approxAtan2(static_cast<float>(y), static_cast<float>(x)));
  };
  const auto asinBound = [](double x) { return x / std::sqrt(1.0 - x * x); };
  const double rho = reach.radius_m;
  const double h = std::sqrt(c.x() * c.x() + c.y() * c.y()), d = c.norm();
  if (!(h > 1.01 * rho) || !(d > 2.0 * rho)) return {};
  // Each half width at most the sphere's; the points' horizontal distances lie in h_lo .. h_hi.
  const double across = std::min(reach.across_m, rho), along = std::min(reach.along_m, rho),
               z_half = std::min(reach.z_half_m, rho);
  const double h_lo = h - along, h_hi = std::sqrt((h + along) * (h + along) + across * across);
  // Azimuth: a point's offset from c's is at most the sphere's angular radius, and at most
  // atan(across / h_lo) (its along-sight distance is at least h_lo > 0).
  const double daz = std::min(asinBound(rho / h), atan2f(across, h_lo));
  // Elevation: within the sphere's angular radius of c's, and between that of the lowest
  // height at the horizontal distance making it steepest and that of the highest height at
  // the one making it steepest upwards (the tighter bound for a flat block).
  const double del = asinBound(rho / d), el = atan2f(c.z(), h);
  const double z_lo = c.z() - z_half, z_hi = c.z() + z_half;
  const double el_lo = std::max(el - del, atan2f(z_lo, z_lo > 0 ? h_hi : h_lo));
  const double el_hi = std::min(el + del, atan2f(z_hi, z_hi > 0 ? h_lo : h_hi));
  const double az = atan2f(c.y(), c.x()) + kPiD, margin = kAngleMargin * (1.0 + d / h);
  BinSpan s;
  s.col_lo = static_cast<long>(std::floor((az - daz - margin) * grid.cols_per_rad));
  s.col_hi = static_cast<long>(std::floor((az + daz + margin) * grid.cols_per_rad));
  s.row_lo = std::max(
      0L, static_cast<long>(std::floor((el_lo + 0.5 * kPiD - margin) * grid.rows_per_rad)));
  s.row_hi =
      std::min(static_cast<long>(grid.rows) - 1,
               static_cast<long>(std::floor((el_hi + 0.5 * kPiD + margin) * grid.rows_per_rad)));
  if (s.col_hi - s.col_lo + 1 >= grid.cols) return {};
  return s;
}

}  // namespace unilips::densify::detail
