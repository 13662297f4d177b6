#include "unilips/eval/detection.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "unilips/core/labels.hpp"

namespace unilips::eval {
namespace {

using core::Box3;

constexpr int kBins = 101;             // recall points 0, 0.01, ..., 1
constexpr int kFirstBin = 11;          // round(100 * min_recall) + 1, min_recall = 0.1
constexpr double kMinPrecision = 0.1;  // AP clips precision below this
constexpr int kNumTp = 5;              // trans, scale, orient, vel, attr
using Curve = std::array<double, kBins>;

// The devkit's DetectionMetricData: precision, confidence and the TP-error curves per bin.
struct Curves {
  Curve precision{}, confidence{};
  std::array<Curve, kNumTp> err{};
};

Curves noPredictions() {
  Curves c;
  for (Curve& e : c.err) e.fill(1.0);
  return c;
}

// numpy.interp for non-decreasing xp: the last xp[j] <= x, linear towards xp[j + 1].
double npInterp(double x, const std::vector<double>& xp, const std::vector<double>& fp, double left,
                double right) {
  const std::size_t n = xp.size();
  if (x > xp[n - 1]) return right;
  if (x < xp[0]) return left;
  const std::size_t j =
      static_cast<std::size_t>(std::upper_bound(xp.begin(), xp.end(), x) - xp.begin()) - 1;
  if (j == n - 1 || xp[j] == x) return fp[j];
  return (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]) * (x - xp[j]) + fp[j];
}

double bevDistance(const Box3& a, const Box3& b) {
  return (a.centre.head<2>() - b.centre.head<2>()).norm();
}

// IoU with centres and yaw aligned: the intersection is the product of the smaller sizes.
double alignedIoU(const Box3& a, const Box3& b) {
  const double inter = a.size_lwh.cwiseMin(b.size_lwh).prod();
  const double uni = a.size_lwh.prod() + b.size_lwh.prod() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

// |(a - b + pi) mod 2 pi - pi| with Python's non-negative modulo: in [0, pi].
double yawDifference(double a, double b) {
  constexpr double kPeriod = 2 * M_PI;
  double m = std::fmod(a - b + kPeriod / 2, kPeriod);
  if (m < 0) m += kPeriod;
  double d = m - kPeriod / 2;
  if (d > M_PI) d -= 2 * M_PI;
  return std::abs(d);
}

bool isMovingBox(const Box3& b) {
  return b.moving || core::isMoving(b.label);
}

// Boxes of one class, per frame, after filtering.
struct ClassBoxes {
  std::vector<std::vector<const Box3*>> gt, pred;
  int num_gt = 0, num_pred = 0;
};

// The devkit's accumulate() for one class and match threshold.
Curves accumulate(const ClassBoxes& cb, double threshold) {
  if (cb.num_gt == 0) return noPredictions();
  struct Pred {
    std::size_t frame;
    const Box3* box;
  };
  std::vector<Pred> preds;
  for (std::size_t f = 0; f < cb.pred.size(); ++f)
    for (const Box3* p : cb.pred[f]) preds.push_back({f, p});
  // sorted((score, index))[::-1]: descending score, equal scores the later index first.
  std::vector<std::size_t> order(preds.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (preds[a].box->score != preds[b].box->score)
      return preds[a].box->score > preds[b].box->score;
    return a > b;
  });

  std::vector<std::vector<char>> taken(cb.gt.size());
  for (std::size_t f = 0; f < cb.gt.size(); ++f) taken[f].assign(cb.gt[f].size(), 0);
  std::vector<double> tp, fp, conf, match_conf;
  std::array<std::vector<double>, kNumTp> match_err;
  for (std::size_t k : order) {
    const Pred& p = preds[k];
    double min_dist = std::numeric_limits<double>::infinity();
    std::size_t match = 0;
    for (std::size_t g = 0; g < cb.gt[p.frame].size(); ++g) {
      if (taken[p.frame][g]) continue;
      const double d = bevDistance(*cb.gt[p.frame][g], *p.box);
      if (d < min_dist) {
        min_dist = d;
        match = g;
      }
    }
    const bool is_match = min_dist < threshold;
    tp.push_back((tp.empty() ? 0.0 : tp.back()) + (is_match ? 1 : 0));
    fp.push_back((fp.empty() ? 0.0 : fp.back()) + (is_match ? 0 : 1));
    conf.push_back(p.box->score);
    if (!is_match) continue;
    taken[p.frame][match] = 1;
    const Box3& gt = *cb.gt[p.frame][match];
    match_err[0].push_back(min_dist);
    match_err[1].push_back(1 - alignedIoU(gt, *p.box));
    match_err[2].push_back(yawDifference(gt.yaw, p.box->yaw));
    match_err[3].push_back((gt.velocity_xy - p.box->velocity_xy).norm());
    match_err[4].push_back(isMovingBox(gt) == isMovingBox(*p.box) ? 0.0 : 1.0);
    match_conf.push_back(p.box->score);
  }
  if (match_conf.empty()) return noPredictions();

  std::vector<double> prec(tp.size()), rec(tp.size());
  for (std::size_t i = 0; i < tp.size(); ++i) {
    prec[i] = tp[i] / (fp[i] + tp[i]);
    rec[i] = tp[i] / static_cast<double>(cb.num_gt);
  }
  Curves c;
  for (int i = 0; i < kBins; ++i) {
    const double r = i == kBins - 1 ? 1.0 : i * 0.01;  // numpy.linspace(0, 1, 101)
    c.precision[i] = npInterp(r, rec, prec, prec[0], 0.0);
    c.confidence[i] = npInterp(r, rec, conf, conf[0], 0.0);
  }
  // Cumulative means in matching order, interpolated at the bin confidences (ascending).
  const std::vector<double> conf_up(match_conf.rbegin(), match_conf.rend());
  for (int k = 0; k < kNumTp; ++k) {
    std::vector<double> mean(match_err[k].size());
    double sum = 0;
    for (std::size_t i = 0; i < mean.size(); ++i) {
      sum += match_err[k][i];
      mean[i] = sum / static_cast<double>(i + 1);
    }
    const std::vector<double> mean_up(mean.rbegin(), mean.rend());
    for (int i = 0; i < kBins; ++i)
      c.err[k][i] = npInterp(c.confidence[i], conf_up, mean_up, mean_up.front(), mean_up.back());
  }
  return c;
}

// The devkit's calc_ap with min_recall = min_precision = 0.1, as a fraction.
double averagePrecision(const Curves& c) {
  double sum = 0;
  for (int i = kFirstBin; i < kBins; ++i) sum += std::max(c.precision[i] - kMinPrecision, 0.0);
  return sum / (kBins - kFirstBin) / (1.0 - kMinPrecision);
}

// The devkit's calc_tp: mean over bins 11 .. the last with non-zero confidence; 1 if none.
double tpError(const Curves& c, int k) {
  int last = 0;
  for (int i = 0; i < kBins; ++i)
    if (c.confidence[i] != 0) last = i;
  if (last < kFirstBin) return 1.0;
  double sum = 0;
  for (int i = kFirstBin; i <= last; ++i) sum += c.err[k][i];
  return sum / (last - kFirstBin + 1);
}

void checkConfig(const DetectionEvalConfig& cfg) {
  if (cfg.match_thresholds_m.empty())
    throw std::invalid_argument("evaluateDetection: no match thresholds");
  for (double t : cfg.match_thresholds_m)
    if (!(t > 0)) throw std::invalid_argument("evaluateDetection: match thresholds must be > 0");
  if (!(cfg.tp_threshold_m > 0))
    throw std::invalid_argument("evaluateDetection: tp_threshold_m must be > 0");
  if (cfg.max_boxes_per_frame < 0)
    throw std::invalid_argument("evaluateDetection: max_boxes_per_frame must be >= 0");
}

double rangeOf(const DetectionEvalConfig& cfg, uint16_t cls) {
  const auto it = cfg.max_range_m.find(cls);
  return it == cfg.max_range_m.end() ? cfg.default_max_range_m : it->second;
}

// At most max_boxes_per_frame predictions: the highest scores, kept in their order.
std::vector<const Box3*> cappedPredictions(const std::vector<Box3>& pred, int max_boxes) {
  std::vector<std::size_t> idx(pred.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  if (pred.size() > static_cast<std::size_t>(max_boxes)) {
    std::stable_sort(idx.begin(), idx.end(),
                     [&](std::size_t a, std::size_t b) { return pred[a].score > pred[b].score; });
    idx.resize(static_cast<std::size_t>(max_boxes));
    std::sort(idx.begin(), idx.end());
  }
  std::vector<const Box3*> out;
  for (std::size_t i : idx) out.push_back(&pred[i]);
  return out;
}

ClassBoxes gatherClass(const std::vector<DetectionFrame>& frames,
                       const std::vector<std::vector<const Box3*>>& capped,
                       const DetectionEvalConfig& cfg, uint16_t cls) {
  const double range = rangeOf(cfg, cls);
  const auto keep = [&](const Box3& b) {
    return core::toStatic(b.label) == cls && b.centre.head<2>().norm() < range;
  };
  ClassBoxes cb;
  cb.gt.resize(frames.size());
  cb.pred.resize(frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (const Box3& g : frames[f].gt)
      if (keep(g) && g.num_points > 0) cb.gt[f].push_back(&g);
    for (const Box3* p : capped[f])
      if (keep(*p)) cb.pred[f].push_back(p);
    cb.num_gt += static_cast<int>(cb.gt[f].size());
    cb.num_pred += static_cast<int>(cb.pred[f].size());
  }
  return cb;
}

ClassDetectionMetrics evaluateClass(const ClassBoxes& cb, const DetectionEvalConfig& cfg,
                                    uint16_t cls) {
  ClassDetectionMetrics m;
  m.label = cls;
  m.num_gt = cb.num_gt;
  m.num_pred = cb.num_pred;
  const Curves* tp_curves = nullptr;
  std::vector<Curves> curves;
  curves.reserve(cfg.match_thresholds_m.size() + 1);
  double ap_sum = 0;
  for (double t : cfg.match_thresholds_m) {
    curves.push_back(accumulate(cb, t));
    const double ap = averagePrecision(curves.back());
    m.ap_by_threshold[t] = 100 * ap;
    ap_sum += ap;
    if (t == cfg.tp_threshold_m) tp_curves = &curves.back();
  }
  m.ap_pct = 100 * ap_sum / static_cast<double>(cfg.match_thresholds_m.size());
  if (tp_curves == nullptr) {
    curves.push_back(accumulate(cb, cfg.tp_threshold_m));
    tp_curves = &curves.back();
  }
  m.ate_m = tpError(*tp_curves, 0);
  m.ase = tpError(*tp_curves, 1);
  m.aoe_rad = tpError(*tp_curves, 2);
  m.ave_mps = tpError(*tp_curves, 3);
  m.aae = cfg.use_attribute_error ? tpError(*tp_curves, 4) : 1.0;
  return m;
}

}  // namespace

DetectionEvalConfig paperSingleThresholdConfig() {
  DetectionEvalConfig cfg;
  cfg.match_thresholds_m = {6.0};
  cfg.max_range_m.clear();
  cfg.default_max_range_m = 250;
  return cfg;
}

DetectionMetrics evaluateDetection(const std::vector<DetectionFrame>& frames,
                                   const DetectionEvalConfig& config) {
  checkConfig(config);
  std::vector<std::vector<const Box3*>> capped;
  capped.reserve(frames.size());
  for (const DetectionFrame& f : frames)
    capped.push_back(cappedPredictions(f.pred, config.max_boxes_per_frame));

  DetectionMetrics out;
  std::vector<uint16_t> seen;
  for (uint16_t id : config.classes) {
    const uint16_t cls = core::toStatic(id);
    if (std::find(seen.begin(), seen.end(), cls) != seen.end()) continue;  // listed twice
    seen.push_back(cls);
    const ClassBoxes cb = gatherClass(frames, capped, config, cls);
    if (cb.num_gt > 0) out.per_class.push_back(evaluateClass(cb, config, cls));
  }
  if (out.per_class.empty()) return out;  // mAP 0, TP errors 1, NDS 0
  out.map_pct = out.mate_m = out.mase = out.maoe_rad = out.mave_mps = out.maae = 0;
  for (const ClassDetectionMetrics& c : out.per_class) {
    out.map_pct += c.ap_pct;
    out.mate_m += c.ate_m;
    out.mase += c.ase;
    out.maoe_rad += c.aoe_rad;
    out.mave_mps += c.ave_mps;
    out.maae += c.aae;
  }
  const double n = static_cast<double>(out.per_class.size());
  for (double* v : {&out.map_pct, &out.mate_m, &out.mase, &out.maoe_rad, &out.mave_mps, &out.maae})
    *v /= n;
  double tp_score = 0;
  for (double e : {out.mate_m, out.mase, out.maoe_rad, out.mave_mps, out.maae})
    tp_score += std::max(0.0, 1.0 - e);
  out.nds_pct = 100 * (5 * out.map_pct / 100 + tp_score) / 10;
  return out;
}

}  // namespace unilips::eval
