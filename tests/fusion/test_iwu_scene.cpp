// f_IWU on a synthetic scene: a wall seen by every scan and a "ghost" (a box left in the map by
// a mover) that only the first scan saw; the later scans look through its place at the wall.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "unilips/fusion/iwu.hpp"

using namespace unilips::fusion;

namespace {

constexpr float kWallX = 10.f;
const Eigen::Vector3f kBoxLo(4.8f, -0.5f, 1.f), kBoxHi(5.f, 0.5f, 2.f);

// Ray parameter of the first hit of the box, or +inf.
float hitBox(const Eigen::Vector3f& o, const Eigen::Vector3f& d) {
  float t0 = 0.f, t1 = std::numeric_limits<float>::infinity();
  for (int a = 0; a < 3; ++a) {
    float ta = (kBoxLo[a] - o[a]) / d[a], tb = (kBoxHi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1 ? t0 : std::numeric_limits<float>::infinity();
}

// A scan from a sensor at `origin` (world axes): 0.2 deg rays, azimuth +-40, elevation +-15.
std::vector<Eigen::Vector3f> castScan(const Eigen::Vector3f& origin, bool with_ghost) {
  constexpr float kDeg = 3.14159265f / 180.f;
  std::vector<Eigen::Vector3f> pts;
  for (float az = -40.f; az <= 40.f; az += 0.2f)
    for (float el = -15.f; el <= 15.f; el += 0.2f) {
      const Eigen::Vector3f d(std::cos(el * kDeg) * std::cos(az * kDeg),
                              std::cos(el * kDeg) * std::sin(az * kDeg), std::sin(el * kDeg));
      float t = (kWallX - origin.x()) / d.x();
      if (with_ghost) t = std::min(t, hitBox(origin, d));
      pts.push_back(t * d);  // sensor frame
    }
  return pts;
}

struct Scene {
  std::vector<Eigen::Vector3f> map;
  std::size_t wall_points = 0;  // map[0, wall_points) is the wall, the rest the ghost
  std::vector<Eigen::Vector3f> origins;
};

Scene makeScene() {
  Scene s;
  for (int y = -60; y <= 60; ++y)
    for (int z = -10; z <= 40; ++z) s.map.emplace_back(kWallX, 0.1f * y, 0.1f * z);
  s.wall_points = s.map.size();
  for (int y = -5; y <= 5; ++y)
    for (int z = 10; z <= 20; ++z) s.map.emplace_back(kBoxLo.x(), 0.1f * y, 0.1f * z);
  s.origins = {{0, 0, 1.5f}, {0, -1, 1.5f}, {0, -0.5f, 1.5f}, {0, 0.5f, 1.5f}, {0, 1, 1.5f}};
  return s;
}

// Runs f_IWU over the scene's scans; the ghost is in the first one only.
std::vector<uint8_t> run(const Scene& s, const std::vector<LabelCounts>& counts,
                         const IwuConfig& config, std::vector<float>* p = nullptr) {
  const MapIndex index(s.map);
  StaticProbability iwu(s.map, index, counts, config);
  for (std::size_t k = 0; k < s.origins.size(); ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = s.origins[k].cast<double>();
    iwu.addScan(castScan(s.origins[k], k == 0), T);
  }
  if (p) *p = iwu.probability();
  return iwu.isStatic();
}

std::size_t countStatic(const std::vector<uint8_t>& st, std::size_t b, std::size_t e) {
  return static_cast<std::size_t>(std::count(st.begin() + b, st.begin() + e, 1));
}

std::vector<LabelCounts> labelled(const Scene& s, bool ghost_labelled) {
  std::vector<LabelCounts> counts(s.map.size());
  for (std::size_t i = 0; i < s.map.size(); ++i) {
    if (i < s.wall_points) {
      counts[i].add(50);  // building: C = 1
    } else if (ghost_labelled) {
      counts[i].add(10);  // car: C = 1
    }
  }
  return counts;
}

// These scenes start from P = 0 (a point must be observed to be kept), where one observation
// decides; the pipeline's default starts from tau_s (iwu.hpp).
IwuConfig fromZero() {
  IwuConfig c;
  c.initial_p = 0.0;
  return c;
}

}  // namespace

// The paper's rule from P = 0: the unlabelled ghost (C = 0.5) observed once gets
// P = 0.3 * 1.5 = 0.45 and is removed; the wall, observed by all five scans, stays. From
// tau_s the same ghost ends at 0.7 * 0.5 + 0.45 = 0.8 and stays: no later scan point comes
// near it (the free-space variant below removes such ghosts).
TEST(IwuGhost, SeenOnceRemovedWallKept) {
  const Scene s = makeScene();
  std::vector<float> p;
  const auto st = run(s, labelled(s, false), fromZero(), &p);
  const auto from_tau = run(s, labelled(s, false), IwuConfig{});
  EXPECT_EQ(countStatic(from_tau, s.wall_points, s.map.size()), s.map.size() - s.wall_points);
  EXPECT_EQ(countStatic(st, 0, s.wall_points), s.wall_points);
  EXPECT_EQ(countStatic(st, s.wall_points, s.map.size()), 0u);
  for (std::size_t i = s.wall_points; i < s.map.size(); ++i) EXPECT_NEAR(p[i], 0.45, 1e-6);
}

// Why one update per map point and scan is the default: per scan point, each ghost map point is
// the nearest of dozens of the first scan's points (1.7 cm ray spacing at 4.8 m) and becomes
// static from that one observation.
TEST(IwuGhost, PerScanPointKeepsDenseGhost) {
  const Scene s = makeScene();
  IwuConfig config = fromZero();
  config.one_update_per_map_point_per_scan = false;
  const auto st = run(s, labelled(s, false), config);
  EXPECT_EQ(countStatic(st, s.wall_points, s.map.size()), s.map.size() - s.wall_points);
}

// From P = 0, a ghost labelled car (C = 1) observed once gets P = 0.6 >= 0.5: the paper's rule
// keeps it, as no later scan point lies near it. Free-space evidence: the later scans saw the wall
// through it, P = 0.6 * 0.7^4 = 0.144, and it is removed; the wall is unaffected.
TEST(IwuGhost, FreeSpaceRemovesGhostThePaperRuleKeeps) {
  const Scene s = makeScene();
  const auto counts = labelled(s, true);
  const auto paper = run(s, counts, fromZero());
  EXPECT_EQ(countStatic(paper, s.wall_points, s.map.size()), s.map.size() - s.wall_points);
  EXPECT_EQ(countStatic(paper, 0, s.wall_points), s.wall_points);
  IwuConfig config = fromZero();
  config.free_space_evidence = true;
  std::vector<float> p;
  const auto fs = run(s, counts, config, &p);
  EXPECT_EQ(countStatic(fs, s.wall_points, s.map.size()), 0u);
  EXPECT_EQ(countStatic(fs, 0, s.wall_points), s.wall_points);
  for (std::size_t i = s.wall_points; i < s.map.size(); ++i)
    EXPECT_NEAR(p[i], 0.6 * std::pow(0.7, 4), 1e-6);
}
