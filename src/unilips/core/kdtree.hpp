#pragma once
// 3D KD-tree over a point array (nanoflann behind a small interface; the header stays light).
// The tree keeps a copy of the points, so the caller's vector may go away.
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

namespace unilips::core {

struct Neighbor {
  std::size_t index = 0;  // into the points the tree was built on
  float distance_sq = 0;  // squared Euclidean distance, m^2
};

class KdTree {
 public:
  explicit KdTree(std::vector<Eigen::Vector3f> points, std::size_t leaf_size = 10);
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;

  std::size_t size() const;
  const std::vector<Eigen::Vector3f>& points() const;
  // All points within radius_m of q, sorted by distance.
  std::vector<Neighbor> radius(const Eigen::Vector3f& q, float radius_m) const;
  // The k nearest points (fewer if the tree holds fewer), sorted by distance.
  std::vector<Neighbor> knn(const Eigen::Vector3f& q, std::size_t k) const;
  // The nearest point; index == size() when the tree is empty.
  Neighbor nearest(const Eigen::Vector3f& q) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace unilips::core
