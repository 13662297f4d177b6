#include "unilips/outputs/boxes/cuboid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "unilips/core/labels.hpp"

namespace unilips::boxes {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

// Yaw of a box in (-pi/2, pi/2]: a half turn maps a box onto itself.
double normaliseBoxYaw(double yaw) {
  double y = std::remainder(yaw, kPi);  // [-pi/2, pi/2]
  if (y <= -kPi / 2) y += kPi;
  return y;
}

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Convex hull, counter-clockwise, collinear points dropped (Andrew's monotone chain).
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);
  return hull;
}

// Yaw of the principal axis of the points (rad); 0 when they have no spread.
double principalYaw(const std::vector<Eigen::Vector2d>& xy) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : xy) mean += p;
  mean /= static_cast<double>(xy.size());
  double sxx = 0, syy = 0, sxy = 0;
  for (const auto& p : xy) {
    const Eigen::Vector2d d = p - mean;
    sxx += d.x() * d.x(), syy += d.y() * d.y(), sxy += d.x() * d.y();
  }
  return 0.5 * std::atan2(2 * sxy, sxx - syy);
}

// The points' extent along the axes of yaw: [min u, max u] x [min v, max v].
struct Extent {
  double u0, u1, v0, v1;
  double area() const { return (u1 - u0) * (v1 - v0); }
};

Extent extentAt(const std::vector<Eigen::Vector2d>& pts, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Extent e{INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (const auto& p : pts) {
    const double u = c * p.x() + s * p.y(), v = -s * p.x() + c * p.y();
    e.u0 = std::min(e.u0, u), e.u1 = std::max(e.u1, u);
    e.v0 = std::min(e.v0, v), e.v1 = std::max(e.v1, v);
  }
  return e;
}

// Mean distance of (at most ~512 of) the points to the nearest side of their rectangle at yaw:
// the closeness criterion of L-shape fitting (Zhang et al. 2017).
double meanDistanceToSides(const std::vector<Eigen::Vector2d>& xy, double yaw, const Extent& e) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const std::size_t stride = 1 + xy.size() / 512;
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < xy.size(); i += stride, ++n) {
    const double u = c * xy[i].x() + s * xy[i].y(), v = -s * xy[i].x() + c * xy[i].y();
    sum += std::min({u - e.u0, e.u1 - u, v - e.v0, e.v1 - v});
  }
  return sum / static_cast<double>(n);
}

// Candidate yaws in [centre - half, centre + half]: the grid, the window's ends and every hull
// edge direction (modulo 90 deg) inside the window.
std::vector<double> candidateYaws(const std::vector<Eigen::Vector2d>& hull, double centre,
                                  double half, double step) {
  std::vector<double> yaws{centre - half, centre + half};
  for (double d = 0; d <= half; d += step) yaws.push_back(centre + d), yaws.push_back(centre - d);
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % hull.size()] - hull[i];
    const double a = std::atan2(e.y(), e.x());
    // The equivalent of a (mod pi/2) nearest the window centre, and its neighbours.
    const double base = a + std::round((centre - a) / (kPi / 2)) * (kPi / 2);
    for (double y : {base - kPi / 2, base, base + kPi / 2})
      if (std::abs(y - centre) <= half) yaws.push_back(y);
  }
  return yaws;
}

}  // namespace

core::Box3 fitCuboid(const std::vector<Eigen::Vector3f>& points, const CuboidConfig& config) {
  if (!(config.yaw_step_deg > 0) || !(config.yaw_search_deg >= 0) || !(config.area_tolerance >= 0))
    throw std::invalid_argument(
        "fitCuboid: needs yaw_step_deg > 0, yaw_search_deg >= 0 and area_tolerance >= 0");
  core::Box3 box;
  if (points.empty()) return box;
  std::vector<Eigen::Vector2d> xy(points.size());
  double z0 = INFINITY, z1 = -INFINITY;
  for (std::size_t i = 0; i < points.size(); ++i) {
    xy[i] = points[i].head<2>().cast<double>();
    z0 = std::min<double>(z0, points[i].z()), z1 = std::max<double>(z1, points[i].z());
  }
  const double pca_yaw = principalYaw(xy);
  const std::vector<Eigen::Vector2d> hull = convexHull(xy);
  const double half = std::min(config.yaw_search_deg, 90.0) * kDegToRad;
  struct Candidate {
    double yaw;
    Extent extent;
  };
  std::vector<Candidate> candidates{{pca_yaw, extentAt(hull, pca_yaw)}};
  double min_area = candidates.front().extent.area();
  for (double yaw : candidateYaws(hull, pca_yaw, half, config.yaw_step_deg * kDegToRad)) {
    candidates.push_back({yaw, extentAt(hull, yaw)});
    min_area = std::min(min_area, candidates.back().extent.area());
  }
  // Among the near-minimum areas, the rectangle whose sides the points hug.
  const double band = min_area * (1 + config.area_tolerance) + 1e-12;
  const Candidate* best = nullptr;
  double best_gap = INFINITY;
  for (const Candidate& c : candidates) {
    if (c.extent.area() > band) continue;
    const double gap = meanDistanceToSides(xy, c.yaw, c.extent);
    const bool better =
        gap < best_gap - 1e-12 ||
        (gap <= best_gap + 1e-12 && (c.extent.area() < best->extent.area() ||
                                     (c.extent.area() == best->extent.area() &&
                                      std::abs(c.yaw - pca_yaw) < std::abs(best->yaw - pca_yaw))));
    if (better) best = &c, best_gap = std::min(best_gap, gap);
  }
  double best_yaw = best->yaw;
  const Extent e = best->extent;
  double length = e.u1 - e.u0, width = e.v1 - e.v0;
  const double cu = 0.5 * (e.u0 + e.u1), cv = 0.5 * (e.v0 + e.v1);
  const double c = std::cos(best_yaw), s = std::sin(best_yaw);
  box.centre = Eigen::Vector3d(c * cu - s * cv, s * cu + c * cv, 0.5 * (z0 + z1));
  if (width > length) std::swap(length, width), best_yaw += kPi / 2;
  box.size_lwh = Eigen::Vector3d(length, width, z1 - z0);
  box.yaw = normaliseBoxYaw(best_yaw);
  return box;
}

void enforceMinimumSize(core::Box3& box, const Eigen::Vector3d& sensor_xyz,
                        const Eigen::Vector3d& min_lwh) {
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  const Eigen::Vector3d axes[3] = {{c, s, 0}, {-s, c, 0}, {0, 0, 1}};
  const Eigen::Vector3d offset = box.centre - sensor_xyz;
  for (int i = 0; i < 3; ++i) {
    if (!(box.size_lwh[i] < min_lwh[i])) continue;
    const double along = offset.dot(axes[i]);
    const double away = std::abs(along) < 1e-3 ? 0.0 : (along > 0 ? 1.0 : -1.0);
    box.centre += away * 0.5 * (min_lwh[i] - box.size_lwh[i]) * axes[i];
    box.size_lwh[i] = min_lwh[i];
  }
  if (box.size_lwh.y() > box.size_lwh.x()) {
    std::swap(box.size_lwh.x(), box.size_lwh.y());
    box.yaw = normaliseBoxYaw(box.yaw + kPi / 2);
  }
}

Eigen::Vector3d minimumSizeFor(uint16_t label) {
  namespace lbl = core::label;
  switch (core::toStatic(label)) {
    case lbl::kCar:
      return {3.5, 1.5, 1.3};
    case lbl::kTruck:
      return {5.5, 2.0, 2.2};
    case lbl::kBus:
      return {8.0, 2.4, 2.6};
    case lbl::kOnRails:
      return {10.0, 2.4, 2.8};
    case lbl::kOtherVehicle:
      return {3.0, 1.5, 1.4};
    case lbl::kPerson:
      return {0.4, 0.4, 1.2};
    case lbl::kBicycle:
    case lbl::kBicyclist:
      return {1.4, 0.5, 1.2};
    case lbl::kMotorcycle:
    case lbl::kMotorcyclist:
      return {1.6, 0.6, 1.2};
    default:
      return Eigen::Vector3d::Zero();
  }
}

}  // namespace unilips::boxes
