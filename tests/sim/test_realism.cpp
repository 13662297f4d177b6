// The simulated world is no easier than the road: hdl64 scans of the urban scene match the
// real KITTI drive 0013 frames in ../shared/data on the figures below.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "scan_stats.hpp"
#include "sim_fixture.hpp"
#include "unilips/io/kitti_bin.hpp"
#include "unilips/io/sequence.hpp"

using namespace unilips;
using sim::testing::ScanStats;
using sim::testing::SimFixture;

namespace {
const std::filesystem::path kDrive =
    std::filesystem::path(UNILIPS_DATA_DIR) / "kitti_raw/2011_09_26/2011_09_26_drive_0013_sync";
}

TEST(Realism, Hdl64UrbanMatchesRealKitti) {
  ScanStats real, simulated;
  const auto files = io::sortedFiles(kDrive / "velodyne_points/data", ".bin");
  ASSERT_EQ(files.size(), 40u);
  int n_real = 0;
  for (std::size_t i = 0; i < files.size(); i += 5, ++n_real) real.add(io::readKittiBin(files[i]));
  real.finish(n_real);
  auto& f = SimFixture::get();
  const int frames[] = {0, 7, 14, 21, 28};
  for (int i : frames) simulated.add(f.sweep(i).cloud);
  simulated.finish(5);
  std::printf(
      "points/scan real %.0f sim %.0f | >40 m real %.3f sim %.3f | ground real %.3f sim %.3f"
      " | range-histogram TV %.3f\n",
      real.points, simulated.points, real.share_beyond_40m, simulated.share_beyond_40m,
      real.share_ground, simulated.share_ground, simulated.totalVariation(real));
  for (std::size_t b = 0; b < real.range_hist.size(); ++b)
    std::printf("  %3zu-%3zu m: real %.3f sim %.3f\n", b * 10, b * 10 + 10, real.range_hist[b],
                simulated.range_hist[b]);
  // Stated tolerances (real drive 0013: 112-125k points per scan, 7 % beyond 40 m, 61 % of
  // returns more than 1.4 m below the sensor): points per scan within 10 % of the real mean,
  // shares within 3 and 6 points, range histograms within a total variation distance of 0.12.
  EXPECT_NEAR(simulated.points, real.points, 0.10 * real.points);
  EXPECT_NEAR(simulated.share_beyond_40m, real.share_beyond_40m, 0.03);
  EXPECT_NEAR(simulated.share_ground, real.share_ground, 0.06);
  EXPECT_LT(simulated.totalVariation(real), 0.12);
}
