#include "unilips/core/kdtree.hpp"

#include <nanoflann.hpp>

namespace unilips::core {
namespace {

struct Adaptor {
  const std::vector<Eigen::Vector3f>* pts;
  std::size_t kdtree_get_point_count() const { return pts->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*pts)[i][dim]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>,
                                                  Adaptor, 3, std::size_t>;

}  // namespace

struct KdTree::Impl {
  std::vector<Eigen::Vector3f> points;
  Adaptor adaptor;
  Index index;
  Impl(std::vector<Eigen::Vector3f> p, std::size_t leaf)
      : points(std::move(p)),
        adaptor{&points},
        index(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(leaf)) {
    index.buildIndex();
  }
};

KdTree::KdTree(std::vector<Eigen::Vector3f> points, std::size_t leaf_size)
    : impl_(std::make_unique<Impl>(std::move(points), leaf_size)) {}
KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

std::size_t KdTree::size() const {
  return impl_->points.size();
}
const std::vector<Eigen::Vector3f>& KdTree::points() const {
  return impl_->points;
}

std::vector<Neighbor> KdTree::radius(const Eigen::Vector3f& q, float radius_m) const {
  std::vector<std::pair<std::size_t, float>> matches;
  nanoflann::SearchParams params;
  params.sorted = true;
  // nanoflann 1.4 takes the squared radius for the L2 metric.
  impl_->index.radiusSearch(q.data(), radius_m * radius_m, matches, params);
  std::vector<Neighbor> out(matches.size());
  for (std::size_t i = 0; i < matches.size(); ++i) out[i] = {matches[i].first, matches[i].second};
  return out;
}

std::vector<Neighbor> KdTree::knn(const Eigen::Vector3f& q, std::size_t k) const {
  k = std::min(k, size());
  std::vector<std::size_t> idx(k);
  std::vector<float> d2(k);
  if (k == 0) return {};
  const std::size_t found = impl_->index.knnSearch(q.data(), k, idx.data(), d2.data());
  std::vector<Neighbor> out(found);
  for (std::size_t i = 0; i < found; ++i) out[i] = {idx[i], d2[i]};
  return out;
}

Neighbor KdTree::nearest(const Eigen::Vector3f& q) const {
  if (size() == 0) return {size(), 0.f};
  return knn(q, 1).front();
}

}  // namespace unilips::core
