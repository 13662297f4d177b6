#pragma once
// Depth metrics (../shared/METRICS.md, "Depth"; paper §4, Tab. "MAE / RMSE" at 0-80, 80-150,
// 150-250 m): KITTI-style errors of a predicted depth image against a ground-truth one, in bins
// of ground-truth depth, and the density ratio of dense against raw LiDAR frames.
//
// Pixels compared: valid ground truth (> 0 and finite) AND valid prediction (> 0 and finite).
// METRICS.md counts every pixel with valid ground truth; a dense network prediction has a value
// there, so the two agree, but a sparse prediction (projected pseudo-LiDAR) has none at most
// pixels. We therefore report the errors "on predicted pixels" (the usual sparse-LiDAR
// comparison) together with the coverage = compared pixels / valid ground-truth pixels, so a
// prediction cannot look good by predicting little.
#include <Eigen/Core>
#include <cstddef>
#include <opencv2/core.hpp>
#include <vector>

namespace unilips::eval {

struct DepthBinMetrics {
  double lo_m = 0, hi_m = 0;  // ground-truth depth bin [lo_m, hi_m), m
  double mae_m = 0;           // mean |d_gt - d|, m
  double rmse_m = 0;          // sqrt(mean (d_gt - d)^2), m
  double imae = 0;            // mean |1/d_gt - 1/d|, 1/km (KITTI's unit)
  double irmse = 0;           // sqrt(mean (1/d_gt - 1/d)^2), 1/km
  std::size_t pixels = 0;     // compared pixels in the bin, all images
  std::size_t gt_pixels = 0;  // valid ground-truth pixels in the bin, all images
  double coverage = 0;        // pixels / gt_pixels
  int images = 0;             // images with at least one compared pixel in the bin
};
// Errors of a bin without compared pixels (images == 0), and the coverage of a bin without
// ground truth, are NaN.

enum class DepthAveraging {
  per_image,  // errors per image, then the mean over the images with pixels in the bin (KITTI)
  pooled,     // errors over all compared pixels of all images at once
};

struct DepthEvalConfig {
  std::vector<double> bin_edges_m = {0, 80, 150, 250};  // increasing; bin k = [e_k, e_k+1), m
  DepthAveraging averaging = DepthAveraging::per_image;
};

class DepthEvaluator {
 public:
  // Throws std::invalid_argument on fewer than 2 edges or edges not strictly increasing.
  explicit DepthEvaluator(DepthEvalConfig config = {});

  // gt_m, pred_m: CV_32FC1 metres of one image, 0 (or <= 0, non-finite) = no value. Ground
  // truth at or beyond the last edge is not counted. Throws std::invalid_argument on another
  // type or differing sizes. add(gt, pred) = add(imageSums(gt, pred)).
  void add(const cv::Mat& gt_m, const cv::Mat& pred_m);

  struct Sums {  // of per-pixel errors in m and 1/km
    double abs = 0, sq = 0, inv_abs = 0, inv_sq = 0;
  };
  // One image's counts and error sums per bin. Computed apart (from several threads at once)
  // and added in a fixed order, images give the same figures as add(gt, pred) in that order.
  struct ImageSums {
    std::vector<Sums> sums;
    std::vector<std::size_t> pixels, gt_pixels;
  };
  ImageSums imageSums(const cv::Mat& gt_m, const cv::Mat& pred_m) const;
  // Throws std::invalid_argument when `image` has another number of bins.
  void add(const ImageSums& image);

  // One entry per bin, averaged as configured / as asked.
  std::vector<DepthBinMetrics> result() const { return result(config_.averaging); }
  std::vector<DepthBinMetrics> result(DepthAveraging averaging) const;
  int imagesAdded() const { return images_added_; }

 private:
  struct Bin {
    Sums pooled;       // over all compared pixels
    Sums image_means;  // sums over images of each image's MAE, RMSE, iMAE, iRMSE
    std::size_t pixels = 0, gt_pixels = 0;
    int images = 0;
  };
  DepthEvalConfig config_;
  std::vector<Bin> bins_;
  int images_added_ = 0;
};

// Density ratio per range bin: points of the dense frame / points of the raw scan with range
// (Euclidean norm in the sensor frame) in [e_k, e_k+1). NaN where the raw scan has no point in
// the bin. Throws std::invalid_argument on bad edges as DepthEvaluator.
std::vector<double> densityRatio(const std::vector<Eigen::Vector3f>& dense_sensor,
                                 const std::vector<Eigen::Vector3f>& raw_sensor,
                                 const std::vector<double>& bin_edges_m);

// Density ratio over many frames: summed dense counts / summed raw counts per bin (a pooled
// ratio, not the mean of per-frame ratios, so that frames with few raw points in a bin do not
// dominate). Points (addPoints) or valid depth pixels binned by depth (addDepthImages, CV_32FC1).
class DensityAccumulator {
 public:
  explicit DensityAccumulator(std::vector<double> bin_edges_m = {0, 80, 150, 250});
  void addPoints(const std::vector<Eigen::Vector3f>& dense_sensor,
                 const std::vector<Eigen::Vector3f>& raw_sensor);
  void addDepthImages(const cv::Mat& dense_m, const cv::Mat& raw_m);
  // Adds the counts of another accumulator (e.g. one per frame, counted in parallel). Throws
  // std::invalid_argument when its bins differ.
  void merge(const DensityAccumulator& other);
  std::vector<double> ratio() const;  // NaN where no raw count
  const std::vector<std::size_t>& denseCounts() const { return dense_; }
  const std::vector<std::size_t>& rawCounts() const { return raw_; }

 private:
  std::vector<double> edges_;
  std::vector<std::size_t> dense_, raw_;
};

}  // namespace unilips::eval
