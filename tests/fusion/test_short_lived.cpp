// The short-lived rule (fusion/short_lived.hpp) on a hand-made map with hand-made matches: a
// far wall whose 0.1 m points are each matched by one scan, but by scans spread over seconds,
// stays; a trail matched over 0.2 s leaves, unless it is labelled, was seen by two scans, lies
// at the end of the log, or nothing near it was ever matched.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include "unilips/fusion/short_lived.hpp"

using namespace unilips::fusion;

namespace {

constexpr int kScans = 60;  // 10 Hz: 0.0 .. 5.9 s

struct Scene {
  std::vector<Eigen::Vector3f> points;
  std::vector<uint16_t> labels;
  std::vector<uint32_t> observations;
  std::vector<int> scan;  // the one scan that matches each point, -1 = none
};

// 400 wall points (x = 20 m, 0.1 m grid) matched by scans 12..47 in a scrambled order; trails of
// 30 points (0.1 m apart along y, 10 per scan) at x = 10 (scans 20..22), x = 12 (labelled
// road), x = 14 (seen by two scans), x = 16 (scans 57..59: the log's last 0.3 s); one point at
// x = 30 that no scan matched.
Scene scene() {
  Scene s;
  const auto add = [&](const Eigen::Vector3f& p, uint16_t label, uint32_t seen, int scan) {
    s.points.push_back(p);
    s.labels.push_back(label);
    s.observations.push_back(seen);
    s.scan.push_back(scan);
  };
  for (int k = 0; k < 400; ++k)
    add({20.f, 0.1f * static_cast<float>(k % 20), 0.1f * static_cast<float>(k / 20)}, 0, 1,
        12 + (k * 7) % 36);
  const auto trail = [&](float x, uint16_t label, uint32_t seen, int first_scan) {
    for (int k = 0; k < 30; ++k)
      add({x, 0.1f * static_cast<float>(k), 0.5f}, label, seen, first_scan + k / 10);
  };
  trail(10.f, 0, 1, 20);
  trail(12.f, 40, 1, 20);
  trail(14.f, 0, 2, 20);
  trail(16.f, 0, 1, 57);
  add({30.f, 0.f, 0.f}, 0, 1, -1);
  return s;
}

// The matches of every scan: one scan point on each map point that scan matches, exactly on it.
ObservationWindow windowOf(const Scene& s) {
  ObservationWindow w(s.points.size());
  for (int i = 0; i < kScans; ++i) {
    ScanMatches m;
    m.radius_m = 1.f;
    for (std::size_t p = 0; p < s.points.size(); ++p)
      if (s.scan[p] == i) m.match.push_back({static_cast<int>(p), 0.f});
    w.addScan(static_cast<uint32_t>(i), m, 0.3f);
  }
  return w;
}

std::vector<double> times() {
  std::vector<double> t(kScans);
  for (int i = 0; i < kScans; ++i) t[i] = 0.1 * i;
  return t;
}

}  // namespace

TEST(ObservationWindow, KeepsTheFirstAndLastScanMatchingWithinTheRadius) {
  ObservationWindow w(3);
  ScanMatches m;
  m.radius_m = 1.f;
  m.match = {{0, 0.01f}, {1, 0.25f}, {-1, 0.f}};  // point 1 at 0.5 m: beyond 0.3 m
  w.addScan(7, m, 0.3f);
  w.addScan(3, m, 0.3f);
  w.addScan(9, m, 0.3f);
  EXPECT_TRUE(w.seen(0));
  EXPECT_EQ(w.first(0), 3);
  EXPECT_EQ(w.last(0), 9);
  EXPECT_FALSE(w.seen(1));
  EXPECT_FALSE(w.seen(2));
  EXPECT_THROW(w.addScan(1, m, 1.5f), std::invalid_argument);  // beyond the search radius
}

// Scans of many points (the threads share them) matching the same map points, added out of
// order: each map point keeps the smallest and largest scan, as a serial min / max does.
TEST(ObservationWindow, ManyThreadsAndScansOutOfOrderGiveTheSerialWindows) {
  constexpr std::size_t kMap = 1000;
  ObservationWindow w(kMap);
  std::vector<int32_t> first(kMap, std::numeric_limits<int32_t>::max()), last(kMap, -1);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> point(-1, static_cast<int>(kMap) + 10);  // some out of range
  std::uniform_real_distribution<float> d2(0.f, 0.2f);
  std::vector<uint32_t> order(40);
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), rng);
  for (const uint32_t scan : order) {
    ScanMatches m;
    m.radius_m = 1.f;
    // Each scan matches only a part of the map, so the windows differ from point to point.
    const int part = static_cast<int>(scan % 4);
    for (int j = 0; j < 50000; ++j) {
      int p = point(rng);
      if (p >= 0 && p < static_cast<int>(kMap) && p % 4 != part && j % 3 != 0) p = -1;
      m.match.push_back({p, d2(rng)});
      const auto& match = m.match.back();
      if (p >= 0 && p < static_cast<int>(kMap) && match.distance_sq <= 0.3f * 0.3f) {
        first[static_cast<std::size_t>(p)] =
            std::min(first[static_cast<std::size_t>(p)], static_cast<int32_t>(scan));
        last[static_cast<std::size_t>(p)] =
            std::max(last[static_cast<std::size_t>(p)], static_cast<int32_t>(scan));
      }
    }
    w.addScan(scan, m, 0.3f);
  }
  int spread = 0;
  for (std::size_t p = 0; p < kMap; ++p) {
    ASSERT_EQ(w.seen(p), last[p] >= 0) << p;
    if (!w.seen(p)) continue;
    EXPECT_EQ(w.first(p), first[p]) << p;
    EXPECT_EQ(w.last(p), last[p]) << p;
    spread += w.last(p) - w.first(p) > 20;
  }
  EXPECT_GT(spread, 100);
}

TEST(ShortLived, TheTrailLeavesTheWallAndTheExceptionsStay) {
  const Scene s = scene();
  const MapIndex index(s.points);
  const ObservationWindow window = windowOf(s);
  std::vector<uint8_t> is_static(s.points.size(), 1);
  is_static[400] = 0;  // a trail point the IWU already removed: not counted again
  EXPECT_EQ(dropShortLivedUnlabelled(s.points, index, s.labels, s.observations, window, times(),
                                     ShortLivedConfig{}, is_static),
            29u);
  for (std::size_t p = 0; p < s.points.size(); ++p)
    EXPECT_EQ(is_static[p], p >= 400 && p < 430 ? 0 : 1) << p;

  // A window as long as the wall's lets the wall go too; without the edge margin the trail at
  // the log's end goes as well.
  ShortLivedConfig lax;
  lax.max_span_s = 10.0;
  lax.edge_margin_s = 0.0;
  std::vector<uint8_t> all(s.points.size(), 1);
  EXPECT_EQ(dropShortLivedUnlabelled(s.points, index, s.labels, s.observations, window, times(),
                                     lax, all),
            400u + 30u + 30u);
  // Two observations allowed: the twice-seen trail goes; none: the rule is off.
  for (const auto& [max_observations, dropped] : {std::pair{2u, 60u}, std::pair{0u, 0u}}) {
    ShortLivedConfig c;
    c.max_observations = max_observations;
    std::vector<uint8_t> flags(s.points.size(), 1);
    EXPECT_EQ(dropShortLivedUnlabelled(s.points, index, s.labels, s.observations, window, times(),
                                       c, flags),
              dropped)
        << max_observations;
  }
}

namespace {

// The rule evaluated plainly: the radius query for every candidate.
std::vector<uint8_t> plainRule(const std::vector<Eigen::Vector3f>& points, const MapIndex& index,
                               const std::vector<uint16_t>& labels,
                               const std::vector<uint32_t>& observations,
                               const ObservationWindow& w, const std::vector<double>& t,
                               const ShortLivedConfig& c, std::vector<uint8_t> is_static) {
  std::vector<uint8_t> out = is_static;
  std::vector<int> nb;
  for (std::size_t m = 0; m < points.size(); ++m) {
    if (!is_static[m] || labels[m] != 0 || observations[m] > c.max_observations) continue;
    index.radius(points[m], static_cast<float>(c.radius_m), nb);
    int lo = 1 << 30, hi = -1;
    for (int k : nb)
      if (w.seen(k)) lo = std::min(lo, w.first(k)), hi = std::max(hi, w.last(k));
    if (hi < 0) continue;
    const bool cut =
        t[lo] - t.front() < c.edge_margin_s - 1e-3 || t.back() - t[hi] < c.edge_margin_s - 1e-3;
    if (!cut && t[hi] - t[lo] <= c.max_span_s + 1e-3) out[m] = 0;
  }
  return out;
}

}  // namespace

// Random clusters with random windows (short ones for some clusters), random labels and counts:
// the same points leave as with the plain rule, with increasing and with unordered timestamps.
TEST(ShortLived, TheSameVerdictsAsTheRadiusQueryForEveryCandidate) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::vector<Eigen::Vector3f> points;
  std::vector<uint16_t> labels;
  std::vector<uint32_t> observations;
  std::vector<std::pair<int, int>> windows;  // first, last; -1 = never matched
  for (int cluster = 0; cluster < 60; ++cluster) {
    const Eigen::Vector3f centre(8.f * u(rng), 8.f * u(rng), 2.f * u(rng));
    const float spread = 0.2f + 1.5f * u(rng);
    const int start = static_cast<int>(60 * u(rng));
    const int length =
        cluster % 3 == 0 ? 1 + static_cast<int>(5 * u(rng)) : 1 + static_cast<int>(40 * u(rng));
    for (int k = 0; k < 80; ++k) {
      points.push_back(centre + spread * Eigen::Vector3f(u(rng) - .5f, u(rng) - .5f, u(rng) - .5f));
      labels.push_back(u(rng) < 0.2f ? 40 : 0);
      observations.push_back(static_cast<uint32_t>(3 * u(rng)));
      const int first = std::min(59, start + static_cast<int>(length * u(rng)));
      const int last = std::min(59, first + static_cast<int>(3 * u(rng)));
      windows.emplace_back(u(rng) < 0.1f ? -1 : first, last);
    }
  }
  const MapIndex index(points);
  ObservationWindow window(points.size());
  for (int i = 0; i < kScans; ++i) {
    ScanMatches m;
    m.radius_m = 1.f;
    for (std::size_t p = 0; p < points.size(); ++p)
      if (windows[p].first >= 0 && (windows[p].first == i || windows[p].second == i))
        m.match.push_back({static_cast<int>(p), 0.f});
    window.addScan(static_cast<uint32_t>(i), m, 0.3f);
  }
  std::vector<double> unordered = times();
  std::swap(unordered[10], unordered[40]);
  std::size_t dropped_any = 0;
  for (const std::vector<double>& t : {times(), unordered})
    for (const double span : {0.3, 1.0, 2.5}) {
      ShortLivedConfig c;
      c.max_observations = 2;
      c.max_span_s = span;
      std::vector<uint8_t> is_static(points.size(), 1);
      for (std::size_t p = 0; p < points.size(); p += 17) is_static[p] = 0;
      const std::vector<uint8_t> want =
          plainRule(points, index, labels, observations, window, t, c, is_static);
      dropShortLivedUnlabelled(points, index, labels, observations, window, t, c, is_static);
      EXPECT_EQ(is_static, want) << span;
      dropped_any += static_cast<std::size_t>(std::count(want.begin(), want.end(), 0));
    }
  EXPECT_GT(dropped_any, 6u * (points.size() / 17 + 1));  // the rule did drop points
}

TEST(ShortLived, RejectsMismatchedSizesAndBadSettings) {
  const Scene s = scene();
  const MapIndex index(s.points);
  const ObservationWindow window = windowOf(s);
  std::vector<uint8_t> flags(s.points.size(), 1), short_flags(3, 1);
  EXPECT_THROW(dropShortLivedUnlabelled(s.points, index, s.labels, s.observations, window, times(),
                                        {}, short_flags),
               std::invalid_argument);
  ShortLivedConfig bad;
  bad.radius_m = 0.0;
  EXPECT_THROW(dropShortLivedUnlabelled(s.points, index, s.labels, s.observations, window, times(),
                                        bad, flags),
               std::invalid_argument);
  bad = {};
  bad.max_span_s = -1.0;
  EXPECT_THROW(dropShortLivedUnlabelled(s.points, index, s.labels, s.observations, window, times(),
                                        bad, flags),
               std::invalid_argument);
  // A window naming scan 59 with the times of 30 scans.
  EXPECT_THROW(dropShortLivedUnlabelled(s.points, index, s.labels, s.observations, window,
                                        std::vector<double>(30, 0.0), {}, flags),
               std::invalid_argument);
}
