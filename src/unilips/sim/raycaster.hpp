#pragma once
// Embree ray casting against the world: the static mesh as one instance, each moving actor as
// an instance whose transform follows its trajectory. setTime(t) moves the actors; cast() is
// thread-safe between setTime calls.
#include <Eigen/Geometry>
#include <memory>
#include <optional>

#include "unilips/sim/mesh.hpp"
#include "unilips/sim/world.hpp"

namespace unilips::sim {

struct Hit {
  float range_m = 0;                                  // distance along the unit ray
  SurfaceTag tag;                                     // label, instance, material of the surface
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // unit, world frame, facing the ray
};

class RayCaster {
 public:
  explicit RayCaster(const World& world);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // Places every actor at its pose at time t (s); actors not active at t, or farther than
  // radius_m from `centre` (when given), are moved far away: they cannot be hit from there.
  void setTime(double t);
  void setTime(double t, const Eigen::Vector3d& centre, double radius_m);
  double time() const { return time_; }
  // Nearest hit along origin + s * dir (dir unit, world frame) with s in [min_m, max_m].
  std::optional<Hit> cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float min_m,
                          float max_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double time_ = -1;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  double radius_m_ = -1;  // < 0: no limit
};

}  // namespace unilips::sim
