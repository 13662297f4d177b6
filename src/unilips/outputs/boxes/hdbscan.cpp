#include "unilips/outputs/boxes/hdbscan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>

#include "unilips/core/kdtree.hpp"

namespace unilips::boxes {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// lambda = 1 / distance; duplicate points (distance 0) get a large finite lambda instead.
constexpr double kMinDistance = 1e-9;

// Float radius of the edge search: max_edge_m, with infinity as a radius that holds any input.
float searchRadius(double max_edge_m) {
  return static_cast<float>(std::min<double>(max_edge_m, 1e18));
}

// One radius query per point (sorted, the point itself first among equals) gives both the core
// distance and the edge candidates: a core distance of max_edge_m or more keeps every edge of
// the point at max_edge_m or above, so it only matters below, where the query holds it.
struct Neighbourhoods {
  std::vector<std::vector<core::Neighbor>> within;  // per point, all points closer than the radius
  std::vector<float> core_sq;  // squared core distance, m^2; +inf when not below the radius
  std::size_t k = 0;           // min_samples
};

Neighbourhoods neighbourhoods(const core::KdTree& tree, std::size_t k, float radius) {
  const auto& pts = tree.points();
  Neighbourhoods out{std::vector<std::vector<core::Neighbor>>(pts.size()),
                     std::vector<float>(pts.size(), kInf), k};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    out.within[i] = tree.radius(pts[i], radius);
    if (out.within[i].size() >= k) out.core_sq[i] = out.within[i][k - 1].distance_sq;
  }
  return out;
}

struct Edge {
  float weight_sq;  // squared mutual-reachability distance, m^2
  uint32_t a, b;    // a < b
  bool operator<(const Edge& o) const {
    if (weight_sq != o.weight_sq) return weight_sq < o.weight_sq;
    return a != o.a ? a < o.a : b < o.b;
  }
};

// True when a point m among a's min_samples nearest closes a cycle a-m-b whose two other edges
// are strictly lighter than the "long" edge a-b (length^2 d_sq, above both core distances): such
// an edge is in no minimum spanning tree (cycle property), so skipping it changes nothing.
bool bypassed(const std::vector<Eigen::Vector3f>& pts, const Neighbourhoods& nb, uint32_t a,
              uint32_t b, float d_sq) {
  const auto& near = nb.within[a];
  for (std::size_t j = 0; j < std::min(nb.k, near.size()); ++j) {
    const auto m = static_cast<uint32_t>(near[j].index);
    if (m == a || m == b || !(nb.core_sq[m] < d_sq)) continue;
    if ((pts[m] - pts[b]).squaredNorm() < d_sq) return true;
  }
  return false;
}

// Mutual-reachability edges shorter than the radius, less the bypassed ones, sorted.
std::vector<Edge> candidateEdges(const core::KdTree& tree, const Neighbourhoods& nb, float radius) {
  const auto& pts = tree.points();
  const float max_sq = radius * radius;
  std::vector<Edge> edges;
  for (uint32_t a = 0; a < pts.size(); ++a) {
    const float ca = nb.core_sq[a];
    if (!(ca < max_sq)) continue;
    for (const auto& n : nb.within[a]) {
      const auto b = static_cast<uint32_t>(n.index);
      if (b <= a) continue;
      const float cb = nb.core_sq[b];
      const float w = std::max({n.distance_sq, ca, cb});
      if (!(w < max_sq)) continue;
      if (n.distance_sq > std::max(ca, cb) && bypassed(pts, nb, a, b, n.distance_sq)) continue;
      edges.push_back({w, a, b});
    }
  }
  std::sort(edges.begin(), edges.end());
  return edges;
}

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
};

// Single-linkage hierarchy with multi-way nodes: nodes 0..n-1 are the points, node n + i the
// i-th merge. All components that join at one distance are children of one node, so a node's
// children are strictly closer than it; a parent's id is larger than its children's.
struct Hierarchy {
  std::size_t n = 0;
  std::vector<float> weight_sq;                      // per merge node
  std::vector<int> size, first_child, next_sibling;  // per node; size 0 = absorbed node
  std::vector<int> tops;                             // roots of the forest's trees
  void addChild(int parent, int child) {
    next_sibling[child] = first_child[parent];
    first_child[parent] = child;
    size[parent] += size[child];
  }
  bool isMergeAt(int node, float w) const {
    return node >= static_cast<int>(n) && weight_sq[node - n] == w;
  }
};

Hierarchy singleLinkage(std::size_t n, const std::vector<Edge>& edges) {
  Hierarchy h;
  h.n = n;
  h.size.assign(n, 1);
  h.first_child.assign(n, -1);
  h.next_sibling.assign(n, -1);
  UnionFind uf(n);
  std::vector<int> top(n);
  std::iota(top.begin(), top.end(), 0);
  for (const Edge& e : edges) {
    const uint32_t ra = uf.find(e.a), rb = uf.find(e.b);
    if (ra == rb) continue;
    int na = top[ra], nb = top[rb];
    if (!h.isMergeAt(na, e.weight_sq) && h.isMergeAt(nb, e.weight_sq)) std::swap(na, nb);
    int merged = na;
    if (h.isMergeAt(na, e.weight_sq) && h.isMergeAt(nb, e.weight_sq)) {
      for (int c = h.first_child[nb], next = 0; c >= 0; c = next)
        next = h.next_sibling[c], h.addChild(na, c);
      h.first_child[nb] = -1, h.size[nb] = 0;
    } else if (h.isMergeAt(na, e.weight_sq)) {
      h.addChild(na, nb);
    } else {
      merged = static_cast<int>(n + h.weight_sq.size());
      h.weight_sq.push_back(e.weight_sq);
      h.size.push_back(0), h.first_child.push_back(-1), h.next_sibling.push_back(-1);
      h.addChild(merged, na), h.addChild(merged, nb);
    }
    uf.parent[rb] = ra;
    top[ra] = merged;
  }
  for (uint32_t i = 0; i < n; ++i)
    if (uf.find(i) == i) h.tops.push_back(top[i]);
  return h;
}

struct CondensedCluster {
  int parent = -1;
  double birth_lambda = 0;
  double stability = 0;
  bool is_root = false;  // the root continued by the only large tree
  std::vector<int> children;
};

// Top-down over the hierarchy: condensed clusters and, per point, the cluster it falls out of.
struct Condensed {
  std::vector<CondensedCluster> clusters;
  std::vector<int> point_cluster;
};

Condensed condense(const Hierarchy& h, int min_cluster_size) {
  Condensed c;
  c.point_cluster.assign(h.n, -1);
  std::vector<int> cluster_of(h.size.size(), -1);
  std::vector<int> stack;
  const auto fallOut = [&](int node, int cluster, double lambda) {
    CondensedCluster& cc = c.clusters[cluster];
    cc.stability += h.size[node] * (lambda - cc.birth_lambda);
    for (stack.assign(1, node); !stack.empty();) {
      const int x = stack.back();
      stack.pop_back();
      if (x < static_cast<int>(h.n)) c.point_cluster[x] = cluster;
      for (int ch = h.first_child[x]; ch >= 0; ch = h.next_sibling[ch]) stack.push_back(ch);
    }
  };
  const auto newCluster = [&](int node, int parent, double lambda) {
    cluster_of[node] = static_cast<int>(c.clusters.size());
    c.clusters.push_back({parent, lambda, 0.0, false, {}});
    if (parent >= 0) c.clusters[parent].children.push_back(cluster_of[node]);
  };
  const auto large = [&](int node) { return h.size[node] >= min_cluster_size; };
  const auto num_large = std::count_if(h.tops.begin(), h.tops.end(), large);
  for (int top : h.tops)  // children of the virtual root, born at lambda 0; small trees: noise
    if (large(top)) newCluster(top, -1, 0.0), c.clusters.back().is_root = num_large == 1;
  for (int node = static_cast<int>(h.size.size()) - 1; node >= static_cast<int>(h.n); --node) {
    const int cluster = cluster_of[node];
    if (cluster < 0 || h.size[node] == 0) continue;
    const double lambda =
        1.0 / std::max(kMinDistance, std::sqrt(static_cast<double>(h.weight_sq[node - h.n])));
    int children_large = 0;
    for (int ch = h.first_child[node]; ch >= 0; ch = h.next_sibling[ch])
      children_large += large(ch);
    for (int ch = h.first_child[node]; ch >= 0; ch = h.next_sibling[ch]) {
      if (!large(ch)) {
        fallOut(ch, cluster, lambda);
      } else if (children_large == 1) {
        cluster_of[ch] = cluster;  // the cluster goes on, shedding the small sides
      } else {
        c.clusters[cluster].stability += h.size[ch] * (lambda - c.clusters[cluster].birth_lambda);
        newCluster(ch, cluster, lambda);
      }
    }
  }
  return c;
}

// Excess of mass: a cluster is kept when it is more stable than its selected descendants
// together (ties keep the parent, as in scikit-learn). Returns, per condensed cluster, the
// selected cluster its points belong to (itself or an ancestor), or -1.
std::vector<int> selectClusters(const std::vector<CondensedCluster>& clusters,
                                bool allow_single_cluster) {
  const auto n = static_cast<int>(clusters.size());
  std::vector<double> subtree(n, 0);
  std::vector<char> selected(n, 0);
  for (int k = n - 1; k >= 0; --k) {  // children have larger ids than their parent
    double children = 0;
    for (int ch : clusters[k].children) children += subtree[ch];
    const bool eligible = !clusters[k].is_root || allow_single_cluster;
    selected[k] = eligible && (clusters[k].children.empty() || clusters[k].stability >= children);
    subtree[k] = selected[k] ? clusters[k].stability : children;
  }
  std::vector<int> owner(n, -1);
  for (int k = 0; k < n; ++k) {
    const int p = clusters[k].parent;
    owner[k] = p >= 0 && owner[p] >= 0 ? owner[p] : (selected[k] ? k : -1);
  }
  return owner;
}

}  // namespace

std::vector<int> hdbscan(const std::vector<Eigen::Vector3f>& points, const HdbscanConfig& config) {
  if (config.min_cluster_size < 2 || config.min_samples < 1 || !(config.max_edge_m > 0))
    throw std::invalid_argument(
        "hdbscan: needs min_cluster_size >= 2, min_samples >= 1, max_edge_m > 0");
  std::vector<int> labels(points.size(), -1);
  if (points.size() < static_cast<std::size_t>(config.min_cluster_size)) return labels;
  const core::KdTree tree(points);
  const float radius = searchRadius(config.max_edge_m);
  const Neighbourhoods nb =
      neighbourhoods(tree, static_cast<std::size_t>(config.min_samples), radius);
  const Hierarchy h = singleLinkage(points.size(), candidateEdges(tree, nb, radius));
  const Condensed c = condense(h, config.min_cluster_size);
  const std::vector<int> owner = selectClusters(c.clusters, config.allow_single_cluster);
  std::vector<int> renumber(c.clusters.size(), -1);
  int next = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int pc = c.point_cluster[i];
    if (pc < 0 || owner[pc] < 0) continue;
    int& id = renumber[owner[pc]];
    if (id < 0) id = next++;
    labels[i] = id;
  }
  return labels;
}

}  // namespace unilips::boxes
