#include "unilips/eval/depth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "unilips/eval/range_counts.hpp"

namespace unilips::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void checkEdges(const std::vector<double>& edges) {
  bool ok = edges.size() >= 2;
  for (std::size_t k = 1; ok && k < edges.size(); ++k) ok = edges[k] > edges[k - 1];
  if (!ok) throw std::invalid_argument("depth metrics: need >= 2 strictly increasing bin edges");
}

bool valid(float d) {
  return d > 0.f && std::isfinite(d);
}

void checkImages(const cv::Mat& a, const cv::Mat& b, const char* what) {
  if (a.type() != CV_32FC1 || b.type() != CV_32FC1 || a.size() != b.size())
    throw std::invalid_argument(std::string(what) + ": two CV_32FC1 images of one size expected");
}

std::vector<double> ratios(const std::vector<std::size_t>& dense,
                           const std::vector<std::size_t>& raw) {
  std::vector<double> r(raw.size(), kNaN);
  for (std::size_t k = 0; k < raw.size(); ++k)
    if (raw[k] > 0) r[k] = static_cast<double>(dense[k]) / static_cast<double>(raw[k]);
  return r;
}

void countDepths(const cv::Mat& depth, const std::vector<double>& edges,
                 std::vector<std::size_t>& counts) {
  std::vector<int32_t> bins(static_cast<std::size_t>(depth.cols));
  for (int v = 0; v < depth.rows; ++v) {
    detail::depthBins(depth.ptr<float>(v), bins.size(), edges, bins.data());
    for (const int32_t k : bins)
      if (k >= 0) ++counts[static_cast<std::size_t>(k)];
  }
}

}  // namespace

DepthEvaluator::DepthEvaluator(DepthEvalConfig config) : config_(std::move(config)) {
  checkEdges(config_.bin_edges_m);
  bins_.resize(config_.bin_edges_m.size() - 1);
}

DepthEvaluator::ImageSums DepthEvaluator::imageSums(const cv::Mat& gt_m,
                                                    const cv::Mat& pred_m) const {
  checkImages(gt_m, pred_m, "DepthEvaluator::add");
  ImageSums image{std::vector<Sums>(bins_.size()), std::vector<std::size_t>(bins_.size(), 0),
                  std::vector<std::size_t>(bins_.size(), 0)};
  // The ground truth's bins a row at a time (a loop without branches), then the sums in pixel
  // order, as one pass would add them.
  std::vector<int32_t> bins(static_cast<std::size_t>(gt_m.cols));
  for (int v = 0; v < gt_m.rows; ++v) {
    const float* gt = gt_m.ptr<float>(v);
    const float* pred = pred_m.ptr<float>(v);
    detail::depthBins(gt, bins.size(), config_.bin_edges_m, bins.data());
    for (int u = 0; u < gt_m.cols; ++u) {
      const int k = bins[static_cast<std::size_t>(u)];
      if (k < 0) continue;
      const auto bin = static_cast<std::size_t>(k);
      ++image.gt_pixels[bin];
      if (!valid(pred[u])) continue;
      const double e = static_cast<double>(gt[u]) - pred[u];
      const double ie = 1000.0 / gt[u] - 1000.0 / pred[u];  // 1/km
      Sums& s = image.sums[bin];
      s.abs += std::abs(e);
      s.sq += e * e;
      s.inv_abs += std::abs(ie);
      s.inv_sq += ie * ie;
      ++image.pixels[bin];
    }
  }
  return image;
}

void DepthEvaluator::add(const cv::Mat& gt_m, const cv::Mat& pred_m) {
  add(imageSums(gt_m, pred_m));
}

void DepthEvaluator::add(const ImageSums& image) {
  if (image.sums.size() != bins_.size() || image.pixels.size() != bins_.size() ||
      image.gt_pixels.size() != bins_.size())
    throw std::invalid_argument("DepthEvaluator::add: image sums of another number of bins");
  for (std::size_t k = 0; k < bins_.size(); ++k) {
    Bin& bin = bins_[k];
    bin.gt_pixels += image.gt_pixels[k];
    if (image.pixels[k] == 0) continue;
    const Sums& s = image.sums[k];
    const auto n = static_cast<double>(image.pixels[k]);
    bin.pooled.abs += s.abs;
    bin.pooled.sq += s.sq;
    bin.pooled.inv_abs += s.inv_abs;
    bin.pooled.inv_sq += s.inv_sq;
    bin.image_means.abs += s.abs / n;
    bin.image_means.sq += std::sqrt(s.sq / n);
    bin.image_means.inv_abs += s.inv_abs / n;
    bin.image_means.inv_sq += std::sqrt(s.inv_sq / n);
    bin.pixels += image.pixels[k];
    ++bin.images;
  }
  ++images_added_;
}

std::vector<DepthBinMetrics> DepthEvaluator::result(DepthAveraging averaging) const {
  std::vector<DepthBinMetrics> out(bins_.size());
  for (std::size_t k = 0; k < bins_.size(); ++k) {
    const Bin& bin = bins_[k];
    DepthBinMetrics& m = out[k];
    m.lo_m = config_.bin_edges_m[k];
    m.hi_m = config_.bin_edges_m[k + 1];
    m.pixels = bin.pixels;
    m.gt_pixels = bin.gt_pixels;
    m.images = bin.images;
    m.coverage = bin.gt_pixels > 0
                     ? static_cast<double>(bin.pixels) / static_cast<double>(bin.gt_pixels)
                     : kNaN;
    if (bin.images == 0) {
      m.mae_m = m.rmse_m = m.imae = m.irmse = kNaN;
    } else if (averaging == DepthAveraging::per_image) {
      const auto n = static_cast<double>(bin.images);
      m.mae_m = bin.image_means.abs / n;
      m.rmse_m = bin.image_means.sq / n;
      m.imae = bin.image_means.inv_abs / n;
      m.irmse = bin.image_means.inv_sq / n;
    } else {
      const auto n = static_cast<double>(bin.pixels);
      m.mae_m = bin.pooled.abs / n;
      m.rmse_m = std::sqrt(bin.pooled.sq / n);
      m.imae = bin.pooled.inv_abs / n;
      m.irmse = std::sqrt(bin.pooled.inv_sq / n);
    }
  }
  return out;
}

std::vector<double> densityRatio(const std::vector<Eigen::Vector3f>& dense_sensor,
                                 const std::vector<Eigen::Vector3f>& raw_sensor,
                                 const std::vector<double>& bin_edges_m) {
  DensityAccumulator acc(bin_edges_m);
  acc.addPoints(dense_sensor, raw_sensor);
  return acc.ratio();
}

DensityAccumulator::DensityAccumulator(std::vector<double> bin_edges_m)
    : edges_(std::move(bin_edges_m)) {
  checkEdges(edges_);
  dense_.assign(edges_.size() - 1, 0);
  raw_.assign(edges_.size() - 1, 0);
}

void DensityAccumulator::addPoints(const std::vector<Eigen::Vector3f>& dense_sensor,
                                   const std::vector<Eigen::Vector3f>& raw_sensor) {
  detail::countRanges(dense_sensor, edges_, dense_);
  detail::countRanges(raw_sensor, edges_, raw_);
}

void DensityAccumulator::addDepthImages(const cv::Mat& dense_m, const cv::Mat& raw_m) {
  checkImages(dense_m, raw_m, "DensityAccumulator::addDepthImages");
  countDepths(dense_m, edges_, dense_);
  countDepths(raw_m, edges_, raw_);
}

void DensityAccumulator::merge(const DensityAccumulator& other) {
  if (other.edges_ != edges_)
    throw std::invalid_argument("DensityAccumulator::merge: different range bins");
  for (std::size_t b = 0; b < dense_.size(); ++b) {
    dense_[b] += other.dense_[b];
    raw_[b] += other.raw_[b];
  }
}

std::vector<double> DensityAccumulator::ratio() const {
  return ratios(dense_, raw_);
}

}  // namespace unilips::eval
