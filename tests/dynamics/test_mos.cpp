// f_mos on a simulated urban drive: per-point IoU of moving points against the exact ground
// truth, with exact and with perturbed poses; parked cars and static background stay static.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>

#include "mos_fixture.hpp"
#include "unilips/core/se3.hpp"
#include "unilips/dynamics/mos.hpp"

using namespace unilips;
using dynamics::testing::MosFixture;

namespace {

// Frames with a full window on both sides (window 5 in 15 frames).
constexpr int kFirst = 5, kLast = 9;

struct Score {
  long tp = 0, fp = 0, fn = 0;
  long parked = 0, parked_flagged = 0;          // points of parked (non-moving) vehicles
  long background = 0, background_flagged = 0;  // all other static points
  long gt_ground_flagged = 0;
  std::map<uint16_t, std::pair<long, long>> per_class;  // moving class -> (hit, total)

  double iou() const { return 100.0 * tp / std::max(1L, tp + fp + fn); }
  double parkedRate() const { return 100.0 * parked_flagged / std::max(1L, parked); }
  double backgroundRate() const { return 100.0 * background_flagged / std::max(1L, background); }
  void add(const Score& o) {
    tp += o.tp, fp += o.fp, fn += o.fn, parked += o.parked, parked_flagged += o.parked_flagged;
    background += o.background, background_flagged += o.background_flagged;
    for (const auto& [sem, c] : o.per_class) {
      per_class[sem].first += c.first;
      per_class[sem].second += c.second;
    }
  }
  void add(const std::vector<uint8_t>& pred, const std::vector<uint32_t>& gt,
           const std::map<uint16_t, bool>& actor_moving) {
    for (std::size_t i = 0; i < gt.size(); ++i) {
      const uint16_t sem = core::semanticOf(gt[i]);
      const bool truth = core::isMoving(sem), flag = pred[i] != 0;
      tp += truth && flag;
      fp += !truth && flag;
      fn += truth && !flag;
      if (truth) {
        auto& c = per_class[sem];
        c.first += flag;
        ++c.second;
        continue;
      }
      const auto it = actor_moving.find(core::instanceOf(gt[i]));
      if (core::isMovable(sem) && it != actor_moving.end() && !it->second) {
        ++parked;
        parked_flagged += flag;
      } else {
        ++background;
        background_flagged += flag;
      }
    }
  }
  void print(const char* what) const {
    std::printf(
        "[%s] IoU %.1f %% (TP %ld FP %ld FN %ld); parked flagged %.2f %% of %ld; "
        "background FP %.3f %% of %ld\n",
        what, iou(), tp, fp, fn, parkedRate(), parked, backgroundRate(), background);
    for (const auto& [sem, c] : per_class)
      std::printf("    %-18s recall %5.1f %% of %ld\n", std::string(core::labelName(sem)).c_str(),
                  100.0 * c.first / std::max(1L, c.second), c.second);
  }
};

Score scoreFrames(const MosFixture& f, const std::vector<Eigen::Isometry3d>& poses,
                  const dynamics::MosConfig& config, double* ms_per_scan = nullptr) {
  const auto scans = f.scanPtrs();
  Score s;
  double total_ms = 0;
  for (int i = kFirst; i <= kLast; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto flags = dynamics::segmentMoving(scans, poses, i, config);
    total_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(flags.size(), f.scans[i].size());
    s.add(flags, f.labels[i], f.actor_moving);
  }
  if (ms_per_scan) *ms_per_scan = total_ms / (kLast - kFirst + 1);
  return s;
}

// Every pose moved by 5 cm in a random direction and turned by 0.1 deg about a random axis.
std::vector<Eigen::Isometry3d> perturbed(const std::vector<Eigen::Isometry3d>& poses,
                                         uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<Eigen::Isometry3d> out;
  for (const auto& T : poses) {
    const Eigen::Vector3d t = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized() * 0.05;
    const Eigen::Vector3d w =
        Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized() * (0.1 * M_PI / 180);
    core::Vector6d xi;
    xi << t, w;
    out.push_back(T * core::expSE3(xi));
  }
  return out;
}

// The default urban drive, and two busier ones (seeds whose traffic never touches the ego).
struct Scene {
  uint64_t seed;
  double density;
};
constexpr Scene kScenes[] = {{1, 1.0}, {2, 2.0}, {7, 2.0}};

// Scores every scene with poses from `poses_of`; prints each and returns the pooled score.
template <typename PosesOf>
Score scoreScenes(const char* what, PosesOf poses_of, const dynamics::MosConfig& config = {}) {
  Score all;
  double ms_sum = 0;
  for (const Scene& sc : kScenes) {
    const MosFixture& f = MosFixture::get(sc.seed, sc.density);
    double ms = 0;
    const Score s = scoreFrames(f, poses_of(f), config, &ms);
    ms_sum += ms;
    const std::string name = std::string(what) + ", seed " + std::to_string(sc.seed) +
                             ", traffic " + std::to_string(sc.density).substr(0, 3);
    s.print(name.c_str());
    EXPECT_LT(s.parkedRate(), 2.0) << name;
    all.add(s);
  }
  all.print((std::string(what) + ", all scenes").c_str());
  std::printf("    segmentMoving %.1f ms per scan (window %d)\n", ms_sum / std::size(kScenes),
              config.window);
  return all;
}

}  // namespace

TEST(Mos, MovingIoUWithExactPoses) {
  const Score s = scoreScenes("exact poses", [](const MosFixture& f) { return f.poses; });
  ASSERT_GT(s.tp + s.fn, 10000) << "the drives must show moving actors";
  ASSERT_GT(s.parked, 20000) << "the drives must show parked cars";
  EXPECT_GE(s.iou(), 50.0);
  EXPECT_LT(s.parkedRate(), 2.0);
  EXPECT_LT(s.backgroundRate(), 0.5);
}

TEST(Mos, RobustToPoseNoise) {
  const Score s = scoreScenes("poses +-5 cm, 0.1 deg",
                              [](const MosFixture& f) { return perturbed(f.poses, 7); });
  EXPECT_GE(s.iou(), 40.0);
  EXPECT_LT(s.parkedRate(), 2.0);
  EXPECT_LT(s.backgroundRate(), 1.0);
}

// The sequence form gives the same flags as the per-scan form.
TEST(Mos, SequenceMatchesPerScan) {
  auto& f = MosFixture::get(2, 2.0);
  const auto scans = f.scanPtrs();
  const auto t0 = std::chrono::steady_clock::now();
  const auto all = dynamics::segmentMovingSequence(scans, f.poses);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("    segmentMovingSequence %.1f ms per scan\n", ms / scans.size());
  ASSERT_EQ(all.size(), scans.size());
  for (std::size_t i : {std::size_t{0}, std::size_t{7}, scans.size() - 1})
    EXPECT_EQ(all[i], dynamics::segmentMoving(scans, f.poses, i)) << "scan " << i;
}

TEST(Mos, RejectsMismatchedInputs) {
  const core::PointCloud a, b;
  const std::vector<const core::PointCloud*> scans = {&a, &b};
  const std::vector<Eigen::Isometry3d> one_pose(1, Eigen::Isometry3d::Identity());
  const std::vector<Eigen::Isometry3d> two_poses(2, Eigen::Isometry3d::Identity());
  EXPECT_THROW(dynamics::segmentMoving(scans, one_pose, 0), std::invalid_argument);
  EXPECT_THROW(dynamics::segmentMoving(scans, two_poses, 2), std::invalid_argument);
  EXPECT_THROW(dynamics::segmentMoving({&a, nullptr}, two_poses, 0), std::invalid_argument);
  EXPECT_TRUE(dynamics::segmentMoving(scans, two_poses, 1).empty());  // empty scans are fine
}
