#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "unilips/eval/depth.hpp"
#include "unilips/eval/range_counts.hpp"
#include "unilips/io/image_png.hpp"

namespace {

using unilips::eval::DensityAccumulator;
using unilips::eval::densityRatio;
using unilips::eval::DepthAveraging;
using unilips::eval::DepthBinMetrics;
using unilips::eval::DepthEvaluator;

cv::Mat image(int rows, int cols, std::vector<float> values) {
  cv::Mat m(rows, cols, CV_32F);
  for (int i = 0; i < rows * cols; ++i) m.at<float>(i / cols, i % cols) = values[i];
  return m;
}

TEST(DepthMetrics, HandComputedErrorsOnPredictedPixels) {
  // Compared: (gt 10, pred 12) and (40, 36). gt 20 has no prediction; pred 5 has no gt.
  DepthEvaluator ev;
  ev.add(image(2, 2, {10, 20, 40, 0}), image(2, 2, {12, 0, 36, 5}));
  const std::vector<DepthBinMetrics> r = ev.result();
  ASSERT_EQ(r.size(), 3u);
  const DepthBinMetrics& b = r[0];
  EXPECT_EQ(b.lo_m, 0.0);
  EXPECT_EQ(b.hi_m, 80.0);
  EXPECT_NEAR(b.mae_m, (2.0 + 4.0) / 2, 1e-9);
  EXPECT_NEAR(b.rmse_m, std::sqrt((4.0 + 16.0) / 2), 1e-9);
  const double i1 = 1000.0 * (1 / 10.0 - 1 / 12.0), i2 = 1000.0 * (1 / 36.0 - 1 / 40.0);  // 1/km
  EXPECT_NEAR(b.imae, (i1 + i2) / 2, 1e-6);
  EXPECT_NEAR(b.irmse, std::sqrt((i1 * i1 + i2 * i2) / 2), 1e-6);
  EXPECT_EQ(b.pixels, 2u);
  EXPECT_EQ(b.gt_pixels, 3u);
  EXPECT_NEAR(b.coverage, 2.0 / 3.0, 1e-12);
  EXPECT_EQ(b.images, 1);
  // Empty bins say so: no pixels, no images, NaN errors and coverage.
  for (int k : {1, 2}) {
    EXPECT_EQ(r[k].pixels, 0u);
    EXPECT_EQ(r[k].gt_pixels, 0u);
    EXPECT_EQ(r[k].images, 0);
    EXPECT_TRUE(std::isnan(r[k].mae_m) && std::isnan(r[k].irmse) && std::isnan(r[k].coverage));
  }
}

TEST(DepthMetrics, BinsAreHalfOpenOnGroundTruthDepth) {
  // Predictions 1 m off everywhere; gt 250 is at the last edge and not counted.
  const std::vector<float> gt = {0.5f, 79.99f, 80.f, 149.99f, 150.f, 249.9f, 250.f, 0.f};
  std::vector<float> pred;
  for (float g : gt) pred.push_back(g + 1.f);
  DepthEvaluator ev;
  ev.add(image(2, 4, gt), image(2, 4, pred));
  const std::vector<DepthBinMetrics> r = ev.result();
  EXPECT_EQ(r[0].pixels, 2u);
  EXPECT_EQ(r[1].pixels, 2u);
  EXPECT_EQ(r[2].pixels, 2u);
  for (const DepthBinMetrics& b : r) EXPECT_NEAR(b.mae_m, 1.0, 1e-4);
  // Configurable edges: one bin [0, 300) holds all seven valid pixels.
  DepthEvaluator wide({{0.0, 300.0}});
  wide.add(image(2, 4, gt), image(2, 4, pred));
  EXPECT_EQ(wide.result().at(0).pixels, 7u);
}

TEST(DepthMetrics, MeanOverImagesDiffersFromPooledPixels) {
  // Image A: 1 pixel 10 m off. Image B: 9 exact pixels. Per image: MAE (10 + 0) / 2 = 5 m,
  // RMSE (10 + 0) / 2 = 5 m; pooled over the 10 pixels: MAE 1 m, RMSE sqrt(100 / 10) m.
  DepthEvaluator ev;
  ev.add(image(1, 1, {20}), image(1, 1, {30}));
  ev.add(image(3, 3, std::vector<float>(9, 20.f)), image(3, 3, std::vector<float>(9, 20.f)));
  const DepthBinMetrics per_image = ev.result(DepthAveraging::per_image)[0];
  const DepthBinMetrics pooled = ev.result(DepthAveraging::pooled)[0];
  EXPECT_NEAR(per_image.mae_m, 5.0, 1e-9);
  EXPECT_NEAR(per_image.rmse_m, 5.0, 1e-9);
  EXPECT_NEAR(pooled.mae_m, 1.0, 1e-9);
  EXPECT_NEAR(pooled.rmse_m, std::sqrt(10.0), 1e-9);
  EXPECT_EQ(per_image.images, 2);
  EXPECT_EQ(pooled.pixels, 10u);
  EXPECT_EQ(ev.result()[0].mae_m, per_image.mae_m);  // per image is the default
  // An image without pixels in a bin does not count towards that bin's mean.
  ev.add(image(1, 1, {100}), image(1, 1, {0}));
  EXPECT_NEAR(ev.result()[0].mae_m, 5.0, 1e-9);
  EXPECT_EQ(ev.result()[1].images, 0);
  EXPECT_EQ(ev.result()[1].gt_pixels, 1u);
  EXPECT_EQ(ev.result()[1].coverage, 0.0);
  EXPECT_EQ(ev.imagesAdded(), 3);
}

TEST(DepthMetrics, KittiPngQuantisationStaysBelowHalfAStep) {
  // Ground truth through the KITTI 16-bit PNG (depth x 256) against the exact depths.
  cv::Mat exact(4, 8, CV_32F);
  for (int i = 0; i < 32; ++i) exact.at<float>(i / 8, i % 8) = 3.0f + 7.3f * static_cast<float>(i);
  const auto path = std::filesystem::temp_directory_path() / "unilips_test_depth_metrics.png";
  unilips::io::writeDepthPng(path, exact);
  const cv::Mat gt = unilips::io::readDepthPng(path);
  std::filesystem::remove(path);
  DepthEvaluator ev;
  ev.add(gt, exact);
  std::size_t pixels = 0;
  for (const DepthBinMetrics& b : ev.result()) {
    pixels += b.pixels;
    if (b.images > 0) {
      EXPECT_LE(b.mae_m, 0.5 / 256 + 1e-6);
    }
  }
  EXPECT_EQ(pixels, 32u);
}

// Image sums computed apart -- here from threads, last image first -- then added in image
// order give bit-identical figures to images added one by one; sums of another bin layout are
// refused.
TEST(DepthMetrics, ImageSumsComputedApartAddUpToTheSameFigures) {
  std::vector<cv::Mat> gt, pred;
  for (int k = 0; k < 6; ++k) {
    gt.push_back(image(2, 3, {10.f + k, 90.f, 200.f - k, 0, 30.f, 149.f}));
    pred.push_back(image(2, 3, {12.f, 85.f + k, 0, 5, 29.5f + 0.1f * k, 140.f}));
  }
  DepthEvaluator one_by_one, apart;
  for (std::size_t k = 0; k < gt.size(); ++k) one_by_one.add(gt[k], pred[k]);
  std::vector<DepthEvaluator::ImageSums> sums(gt.size());
  std::vector<std::thread> threads;
  for (std::size_t k = gt.size(); k-- > 0;)
    threads.emplace_back([&, k] { sums[k] = apart.imageSums(gt[k], pred[k]); });
  for (auto& t : threads) t.join();
  for (const auto& s : sums) apart.add(s);
  const auto a = one_by_one.result(), b = apart.result();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].pixels, b[k].pixels);
    EXPECT_EQ(a[k].gt_pixels, b[k].gt_pixels);
    EXPECT_EQ(a[k].images, b[k].images);
    if (a[k].images == 0) continue;
    EXPECT_EQ(a[k].mae_m, b[k].mae_m);
    EXPECT_EQ(a[k].rmse_m, b[k].rmse_m);
    EXPECT_EQ(a[k].irmse, b[k].irmse);
  }
  EXPECT_EQ(a[0].pixels, 12u);  // 10/12, 30/29.5 per image (gt 0 and pred 0 are not compared)
  EXPECT_EQ(a[2].gt_pixels, 6u);
  DepthEvaluator two_bins(unilips::eval::DepthEvalConfig{{0, 80, 150}, {}});
  EXPECT_THROW(two_bins.add(sums[0]), std::invalid_argument);
}

TEST(DepthMetrics, RejectsBadInput) {
  DepthEvaluator ev;
  EXPECT_THROW(ev.add(cv::Mat::zeros(2, 2, CV_32F), cv::Mat::zeros(2, 3, CV_32F)),
               std::invalid_argument);
  EXPECT_THROW(ev.add(cv::Mat::zeros(2, 2, CV_16U), cv::Mat::zeros(2, 2, CV_16U)),
               std::invalid_argument);
  EXPECT_THROW(DepthEvaluator({{0.0, 80.0, 80.0}}), std::invalid_argument);
  EXPECT_THROW(DepthEvaluator({{80.0}}), std::invalid_argument);
}

// Point at range r along a direction off every axis.
Eigen::Vector3f at(double r) {
  return (Eigen::Vector3d(3, 4, 12) * (r / 13.0)).cast<float>();
}

TEST(DepthMetrics, DensityRatioPerRangeBin) {
  const std::vector<double> edges = {0, 80, 150, 250, 400};
  // 80 m exactly (a float on an axis; at() would round it either way).
  const std::vector<Eigen::Vector3f> raw = {at(5), at(50), {0.f, 80.f, 0.f}, at(200)};
  const std::vector<Eigen::Vector3f> dense = {at(5),    at(5),   at(5),   at(50),
                                              at(79.9), at(100), at(300), at(500)};
  const std::vector<double> r = densityRatio(dense, raw, edges);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_DOUBLE_EQ(r[0], 5.0 / 2.0);  // raw 5, 50; dense 5, 5, 5, 50, 79.9
  EXPECT_DOUBLE_EQ(r[1], 1.0);        // raw 80 (an edge opens the next bin); dense 100
  EXPECT_DOUBLE_EQ(r[2], 0.0);        // raw 200; no dense point
  EXPECT_TRUE(std::isnan(r[3]));      // dense 300 but no raw point; 500 is beyond the edges
}

TEST(DepthMetrics, DensityAccumulatorPoolsCountsOverFrames) {
  // Frame 1: raw 1, dense 4 (ratio 4); frame 2: raw 3, dense 4 (1.33). Pooled: 8 / 4 = 2.
  DensityAccumulator acc({0, 80});
  acc.addPoints({at(1), at(2), at(3), at(4)}, {at(1)});
  acc.addPoints({at(1), at(2), at(3), at(4)}, {at(1), at(2), at(3)});
  EXPECT_DOUBLE_EQ(acc.ratio().at(0), 2.0);
  EXPECT_EQ(acc.denseCounts().at(0), 8u);
  EXPECT_EQ(acc.rawCounts().at(0), 4u);
  // Depth images: valid pixels by depth; 0 and 90 m (beyond the edges) are not counted.
  acc.addDepthImages(image(1, 4, {10, 20, 30, 90}), image(1, 4, {10, 0, 0, 0}));
  EXPECT_EQ(acc.denseCounts().at(0), 11u);
  EXPECT_EQ(acc.rawCounts().at(0), 5u);
}

TEST(DepthMetrics, DensityAccumulatorsOfFramesMergeIntoTheirPool) {
  DensityAccumulator first({0, 80}), second({0, 80}), pooled({0, 80});
  first.addPoints({at(1), at(2), at(3), at(4)}, {at(1)});
  second.addPoints({at(1), at(2), at(3), at(4)}, {at(1), at(2), at(3)});
  pooled.merge(first);
  pooled.merge(second);
  EXPECT_DOUBLE_EQ(pooled.ratio().at(0), 2.0);  // as counted in one accumulator above
  EXPECT_EQ(pooled.denseCounts().at(0), 8u);
  EXPECT_EQ(pooled.rawCounts().at(0), 4u);
  EXPECT_THROW(pooled.merge(DensityAccumulator({0, 50})), std::invalid_argument);
}

}  // namespace

// The density counts equal bins of Eigen's double-precision norm found by binary search, for
// many points in random directions (several batches of the vectorised range loop), points whose
// range is exactly an edge, beyond the last edge, and not finite.
TEST(DepthMetrics, DensityCountsEqualABinarySearchOfEigenNorms) {
  const std::vector<double> edges = {0, 80, 150, 250};
  std::mt19937 rng(9);
  std::normal_distribution<float> dir(0.f, 1.f);
  std::uniform_real_distribution<float> range(0.f, 300.f);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 5000; ++i)
    points.push_back(Eigen::Vector3f(dir(rng), dir(rng), dir(rng)).normalized() * range(rng));
  for (const float e : {80.f, 150.f, 250.f, 0.f}) points.push_back({0.f, e, 0.f});
  points.push_back({std::nanf(""), 1.f, 1.f});
  std::vector<std::size_t> want(edges.size() - 1, 0);
  for (const auto& p : points) {
    const double v = p.cast<double>().norm();
    if (!(v >= edges.front() && v < edges.back())) continue;
    ++want[static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), v) -
                                    edges.begin()) -
           1];
  }
  DensityAccumulator acc(edges);
  acc.addPoints(points, {});
  EXPECT_EQ(acc.denseCounts(), want);
  EXPECT_EQ(acc.rawCounts(), std::vector<std::size_t>(3, 0));
  EXPECT_GT(want[2], 500u);  // every bin is well filled
}

// The row binning of the ground truth (branch-free, vectorised) equals binOf on every finite
// depth above 0 and gives -1 to the rest: edges hit exactly, beyond the last edge, 0, negative,
// NaN and infinite depths, rows longer and shorter than its chunk.
TEST(DepthMetrics, RowBinsEqualBinOf) {
  const std::vector<double> edges = {0, 80, 150, 250};
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> depth(-10.f, 300.f);
  std::vector<float> v;
  for (int i = 0; i < 3000; ++i) v.push_back(depth(rng));
  for (const float e : {0.f, 80.f, 150.f, 250.f, -0.f, 1e-30f, 249.99998f}) v.push_back(e);
  v.push_back(std::numeric_limits<float>::quiet_NaN());
  v.push_back(std::numeric_limits<float>::infinity());
  for (const std::size_t n : {v.size(), std::size_t{513}, std::size_t{7}}) {
    std::vector<int32_t> bins(n, 99);
    unilips::eval::detail::depthBins(v.data(), n, edges, bins.data());
    for (std::size_t i = 0; i < n; ++i) {
      const bool valid = v[i] > 0.f && std::isfinite(v[i]);
      const int want = valid ? unilips::eval::detail::binOf(edges, v[i]) : -1;
      ASSERT_EQ(bins[i], want) << i << ": " << v[i];
    }
  }
}
