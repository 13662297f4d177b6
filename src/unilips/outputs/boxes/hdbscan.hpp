#pragma once
// HDBSCAN (Campello, Moulavi and Sander 2013; McInnes et al. 2017), the clustering of the aligned
// moving points in §3.4 "3D Bounding Boxes".
//
// The steps are the published ones: core distance of a point = distance to its min_samples-th
// nearest point, the point itself counted (as scikit-learn and the hdbscan package count it:
// min_samples = 1 gives core distance 0); mutual-reachability distance max(core_a, core_b, |a-b|);
// its minimum spanning tree; the single-linkage hierarchy; the condensed tree (a split is a split
// only when at least two sides have min_cluster_size points, smaller sides "fall out" as noise of
// the cluster); excess-of-mass selection of the most stable clusters, the root excluded unless
// allow_single_cluster. Components that join at the same distance form one multi-way split, so
// the result does not depend on the order of tied edges (nor on the order of the points).
//
// Speed (ours): the exact minimum spanning tree over all n^2 pairs is too slow at thousands of
// points per frame, so only mutual-reachability edges shorter than max_edge_m are built (KD-tree
// radius queries; edges that the cycle property excludes from every minimum spanning tree are
// skipped) and Kruskal's algorithm with union-find gives the minimum spanning forest. The forest
// is exactly the minimum spanning tree without its edges of max_edge_m or longer, so the
// hierarchy below max_edge_m is exact. Its trees are children of a virtual root, as if they were
// infinitely far apart (a cluster born at the root has birth lambda 0, like the root of exact
// HDBSCAN). The result is exact HDBSCAN when no two clusters are closer than max_edge_m and the
// trees are far apart compared with the clusters' own scales (their true join distance D enters
// exact HDBSCAN only through a birth lambda 1/D, taken as 0); with max_edge_m = infinity it is
// exact HDBSCAN.
#include <Eigen/Core>
#include <limits>
#include <vector>

namespace unilips::boxes {

struct HdbscanConfig {
  // Fewest points of a cluster (points, >= 2). Ours: a pedestrian at 40 m leaves about 15
  // points of 0.3 m voxels in a 3-scan window.
  int min_cluster_size = 10;
  // Neighbours that define the core distance (points, >= 1, the point itself included).
  int min_samples = 5;
  // Longest mutual-reachability edge built (m, > 0; infinity = exact HDBSCAN). Points farther
  // apart than this are never in one cluster. Ours: 1 m, the paper's moving-point neighbourhood.
  double max_edge_m = 1.0;
  // Whether the root may be selected as a cluster when exactly one tree of the forest has at
  // least min_cluster_size points (scikit-learn's option of the same name; off = exact HDBSCAN,
  // where a lone object is split into its densest parts or left as noise). When two or more
  // trees have min_cluster_size points they are always candidate clusters. A selected root keeps
  // all points of its tree (scikit-learn keeps only its densest ones).
  bool allow_single_cluster = false;
};

// A label per point: clusters 0..K-1 numbered in the order of their smallest point index, -1
// noise. Throws std::invalid_argument for a config outside the ranges above.
std::vector<int> hdbscan(const std::vector<Eigen::Vector3f>& points,
                         const HdbscanConfig& config = {});

}  // namespace unilips::boxes
