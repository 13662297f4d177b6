#include "unilips/core/voxel_hash_map.hpp"

#include <sys/mman.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <utility>

#include "unilips/core/hash.hpp"

namespace unilips::core {

namespace {

constexpr std::size_t kInitialSlots = 64;

// Hash of a voxel for the power-of-two tables: the coordinates folded into one word (overlaps
// only cost a collision, the full key is compared), then spread by the splitmix finaliser.
inline uint64_t voxelHash(const Voxel& v) {
  const auto x = static_cast<uint64_t>(static_cast<uint32_t>(v.x()));
  const auto y = static_cast<uint64_t>(static_cast<uint32_t>(v.y()));
  const auto z = static_cast<uint64_t>(static_cast<uint32_t>(v.z()));
  return mixBits((x << 42) ^ (y << 21) ^ z);
}

}  // namespace

VoxelHashMap::VoxelHashMap(double voxel_size_m, std::size_t max_points_per_voxel)
    : voxel_size_m_(voxel_size_m), max_points_(max_points_per_voxel) {
  if (!(voxel_size_m > 0) || max_points_per_voxel == 0 || max_points_per_voxel > 65535)
    throw std::invalid_argument(
        "VoxelHashMap: the voxel size must be positive and the points per voxel 1..65535");
  clear();
}

Voxel VoxelHashMap::voxelOf(const Eigen::Vector3f& p) const {
  return Voxel(static_cast<int>(std::floor(p.x() / voxel_size_m_)),
               static_cast<int>(std::floor(p.y() / voxel_size_m_)),
               static_cast<int>(std::floor(p.z() / voxel_size_m_)));
}

void VoxelHashMap::clear() {
  slots_.clear();
  slots_.resize(kInitialSlots);
  mask_ = kInitialSlots - 1;
  size_ = 0;
}

std::size_t VoxelHashMap::home(const Voxel& v) const {
  return voxelHash(v) & mask_;
}

VoxelHashMap::Slot& VoxelHashMap::slotFor(const Voxel& v) {
  if (2 * (size_ + 1) > slots_.size()) grow();
  for (std::size_t h = home(v);; h = (h + 1) & mask_) {
    Slot& s = slots_[h];
    if (s.points.empty()) {
      s.key = v;
      ++size_;
      return s;
    }
    if (s.key == v) return s;
  }
}

void VoxelHashMap::grow() {
  std::vector<Slot> old(2 * slots_.size());
  old.swap(slots_);
  mask_ = slots_.size() - 1;
  for (Slot& s : old) {
    if (s.points.empty()) continue;
    std::size_t h = home(s.key);
    while (!slots_[h].points.empty()) h = (h + 1) & mask_;
    slots_[h] = std::move(s);
  }
}

// Backward-shift deletion: the entries after the hole that probed past it move into it, so
// probes never need tombstones. Entries only move towards the hole, into slots at or after it
// (cyclically).
void VoxelHashMap::erase(std::size_t i) {
  for (std::size_t j = (i + 1) & mask_; !slots_[j].points.empty(); j = (j + 1) & mask_) {
    const std::size_t k = home(slots_[j].key);
    // The entry at j stays when its home lies cyclically in (i, j].
    if (i <= j ? (i < k && k <= j) : (i < k || k <= j)) continue;
    std::swap(slots_[i], slots_[j]);
    i = j;
  }
  std::vector<Eigen::Vector3f>().swap(slots_[i].points);  // frees the slot and its memory
  --size_;
}

void VoxelHashMap::add(const Eigen::Vector3f& p) {
  auto& bucket = slotFor(voxelOf(p)).points;
  if (bucket.size() < max_points_) bucket.push_back(p);
}

void VoxelHashMap::add(const std::vector<Eigen::Vector3f>& points) {
  for (const auto& p : points) add(p);
}

void VoxelHashMap::removeFarFrom(const Eigen::Vector3f& origin, double max_distance_m) {
  const double max_sq = max_distance_m * max_distance_m;
  // After an erase slot i holds an entry shifted back from later on (or nothing): look again.
  // An entry shifted across the table's end into slot i was checked already; checking it twice
  // gives the same answer.
  for (std::size_t i = 0; i < slots_.size();) {
    const auto& pts = slots_[i].points;
    if (!pts.empty() && (pts.front() - origin).squaredNorm() > max_sq)
      erase(i);
    else
      ++i;
  }
}

std::vector<Eigen::Vector3f> VoxelHashMap::points() const {
  std::vector<Eigen::Vector3f> out;
  out.reserve(size_ * max_points_ / 2);
  for (const Slot& s : slots_) out.insert(out.end(), s.points.begin(), s.points.end());
  return out;
}

std::span<const Eigen::Vector3f> VoxelHashMap::pointsIn(const Voxel& v) const {
  for (std::size_t h = home(v);; h = (h + 1) & mask_) {
    const Slot& s = slots_[h];
    if (s.points.empty()) return {};
    if (s.key == v) return s.points;
  }
}

void VoxelHashMap::prefetch(const Eigen::Vector3f& q) const {
  __builtin_prefetch(&slots_[home(voxelOf(q))]);
}

// Visits q's voxel, then the other 26 in a fixed order; ties go to the first point met.
template <class PointsOf>
bool VoxelHashMap::search(const Eigen::Vector3f& q, const Voxel& c, const PointsOf& pointsOf,
                          Eigen::Vector3f& out, double& distance_m) const {
  const float size = static_cast<float>(voxel_size_m_);
  // Position of q inside its voxel: a neighbour voxel can only hold a point nearer than the
  // best so far when the gap from q to that voxel is smaller, so most of the 26 are skipped.
  const Eigen::Vector3f local = q - c.cast<float>() * size;
  float best = std::numeric_limits<float>::max();
  const Eigen::Vector3f* best_point = nullptr;
  auto visit = [&](int dx, int dy, int dz) {
    const auto gap = [&](int o, int k) {
      return o < 0 ? local[k] : (o > 0 ? size - local[k] : 0.f);
    };
    const float gx = gap(dx, 0), gy = gap(dy, 1), gz = gap(dz, 2);
    if (gx * gx + gy * gy + gz * gz >= best) return;
    const std::span<const Eigen::Vector3f> points =
        pointsOf(9 * (dx + 1) + 3 * (dy + 1) + dz + 1, Voxel(c.x() + dx, c.y() + dy, c.z() + dz));
    for (const Eigen::Vector3f& p : points) {
      const float d = (p - q).squaredNorm();
      if (d < best) {
        best = d;
        best_point = &p;
      }
    }
  };
  visit(0, 0, 0);
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
        if (dx != 0 || dy != 0 || dz != 0) visit(dx, dy, dz);
  if (!best_point) return false;
  out = *best_point;
  distance_m = std::sqrt(best);
  return true;
}

bool VoxelHashMap::nearest(const Eigen::Vector3f& q, Eigen::Vector3f& out,
                           double& distance_m) const {
  return search(
      q, voxelOf(q), [&](int, const Voxel& v) { return pointsIn(v); }, out, distance_m);
}

bool VoxelHashMap::nearest(const Eigen::Vector3f& q, NeighbourMemo& memo, Eigen::Vector3f& out,
                           double& distance_m) const {
  const Voxel c = voxelOf(q);
  if (!memo.valid || memo.centre != c) {
    memo.centre = c;
    memo.valid = true;
    memo.span.fill(0);
  }
  constexpr uint64_t kNone = 1;  // looked up, empty (no point lies at address 1)
  constexpr uint64_t kAddress = (uint64_t{1} << 48) - 1;
  const auto pointsOf = [&](int k, const Voxel& v) -> std::span<const Eigen::Vector3f> {
    uint64_t& e = memo.span[static_cast<std::size_t>(k)];
    if (e == 0) {
      const std::span<const Eigen::Vector3f> points = pointsIn(v);
      const auto address = reinterpret_cast<uintptr_t>(points.data());
      if (address > kAddress) return points;  // not kept: looked up again next time
      e = points.empty() ? kNone : (uint64_t{points.size()} << 48) | address;
    }
    if (e == kNone) return {};
    return {reinterpret_cast<const Eigen::Vector3f*>(e & kAddress), e >> 48};
  };
  return search(q, c, pointsOf, out, distance_m);
}

}  // namespace unilips::core

namespace unilips::core {

namespace {
constexpr std::size_t kHuge = std::size_t{1} << 21;  // 2 MB: the x86-64 huge page
std::size_t roundedToHuge(std::size_t bytes) {
  return (bytes + kHuge - 1) & ~(kHuge - 1);
}
}  // namespace

void* allocateHuge(std::size_t bytes) {
  if (bytes < kHuge) return ::operator new(bytes);
  // A mapping of its own, cut to 2 MB alignment, not a block of glibc's arenas: freed, it goes
  // back to the system at once. The static map's arrays grow by reallocation while millions of
  // cells are open, and the blocks they left behind stayed resident in the arenas (on the
  // 1000-frame drive the build's peak was about 680 MB, 480 MB of it live).
  const std::size_t rounded = roundedToHuge(bytes);
  void* raw =
      mmap(nullptr, rounded + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const auto begin = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t aligned = (begin + kHuge - 1) & ~(kHuge - 1);
  if (aligned > begin) munmap(raw, aligned - begin);
  const std::uintptr_t end = begin + rounded + kHuge;
  if (end > aligned + rounded)
    munmap(reinterpret_cast<void*>(aligned + rounded), end - aligned - rounded);
  void* p = reinterpret_cast<void*>(aligned);
  madvise(p, rounded, MADV_HUGEPAGE);  // a hint: without THP the pages stay 4 KB
  return p;
}

void freeHuge(void* p, std::size_t bytes) {
  if (bytes < kHuge)
    ::operator delete(p);
  else
    munmap(p, roundedToHuge(bytes));
}

namespace {

// f(k) for each point k that is the first met in its voxel of size voxel_m, in input order.
template <class F>
void forFirstInVoxel(const std::vector<Eigen::Vector3f>& points, double voxel_m, const F& f) {
  // A flat set of the voxels met so far (linear probing, at most half full). Sized for a
  // quarter of the points being new voxels and grown when more are; std::unordered_map with
  // reserve(points.size()) cleared and chased a node per point.
  struct Key {
    Voxel v;
    bool used;
  };
  std::size_t cap = kInitialSlots;
  while (cap < points.size() / 2) cap *= 2;
  std::vector<Key> set(cap, Key{Voxel::Zero(), false});
  std::size_t mask = cap - 1, taken = 0;
  const VoxelHashMap grid(voxel_m);
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (2 * (taken + 1) > set.size()) {
      std::vector<Key> old(2 * set.size(), Key{Voxel::Zero(), false});
      old.swap(set);
      mask = set.size() - 1;
      for (const Key& key : old) {
        if (!key.used) continue;
        std::size_t h = voxelHash(key.v) & mask;
        while (set[h].used) h = (h + 1) & mask;
        set[h] = key;
      }
    }
    const Voxel v = grid.voxelOf(points[k]);
    std::size_t h = voxelHash(v) & mask;
    while (set[h].used && set[h].v != v) h = (h + 1) & mask;
    if (set[h].used) continue;
    set[h] = Key{v, true};
    ++taken;
    f(k);
  }
}

}  // namespace

std::vector<Eigen::Vector3f> voxelDownsample(const std::vector<Eigen::Vector3f>& points,
                                             double voxel_m) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(points.size() / 4);
  forFirstInVoxel(points, voxel_m, [&](std::size_t k) { out.push_back(points[k]); });
  return out;
}

std::vector<std::size_t> firstInVoxel(const std::vector<Eigen::Vector3f>& points, double voxel_m) {
  std::vector<std::size_t> out;
  forFirstInVoxel(points, voxel_m, [&](std::size_t k) { out.push_back(k); });
  return out;
}

}  // namespace unilips::core
