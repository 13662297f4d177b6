#include "unilips/sim/segmenter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <stdexcept>
#include <utility>

namespace unilips::sim {
namespace {

namespace lbl = core::label;

// Independent random stream per stage, derived from the user seed (splitmix64 finaliser).
std::mt19937_64 stageRng(uint64_t seed, uint64_t stage) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stage + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return std::mt19937_64(z ^ (z >> 31));
}

double uniform(std::mt19937_64& rng) {
  return std::uniform_real_distribution<double>(0, 1)(rng);
}

// Objects: bleed outward and are never split into pieces.
bool isObject(uint16_t l) {
  return core::isMovable(l) || l == lbl::kPole || l == lbl::kTrafficSign || l == lbl::kTrunk ||
         l == lbl::kOtherObject;
}

// Large background classes that SAM splits into several masks.
bool isStuff(uint16_t l) {
  return l == lbl::kRoad || l == lbl::kParking || l == lbl::kSidewalk || l == lbl::kOtherGround ||
         l == lbl::kBuilding || l == lbl::kFence || l == lbl::kOtherStructure ||
         l == lbl::kVegetation || l == lbl::kTerrain;
}

bool contains(const std::vector<uint16_t>& v, uint16_t l) {
  return std::find(v.begin(), v.end(), l) != v.end();
}

// Voronoi cells of a jittered grid of side `s` (Worley noise): SAM-like pieces of stuff.
struct PieceGrid {
  int s = 0, gw = 0, gh = 0;
  std::vector<float> sx, sy, xs, best;

  PieceGrid(int side, int w, int h, std::mt19937_64& rng)
      : s(side), gw(w / side + 2), gh(h / side + 2), sx(gw * gh), sy(gw * gh), xs(w), best(w) {
    for (int k = 0; k < gw * gh; ++k) {
      sx[k] = static_cast<float>((k % gw + uniform(rng)) * s);
      sy[k] = static_cast<float>((k / gw + uniform(rng)) * s);
    }
    for (int x = 0; x < w; ++x) xs[x] = static_cast<float>(x);
  }
  // Cell per pixel of row y: each seed lowers the running minimum over its 3 cells (vectorises).
  void row(int y, int32_t* arg) {
    const int w = static_cast<int>(xs.size());
    std::fill(best.begin(), best.end(), 1e30f);
    for (int gy = std::max(0, y / s - 1); gy <= std::min(gh - 1, y / s + 1); ++gy)
      for (int gx = 0; gx < gw; ++gx) {
        const int k = gy * gw + gx, x0 = std::max(0, (gx - 1) * s), x1 = std::min(w, (gx + 2) * s);
        const float cx = sx[k], dy2 = (sy[k] - y) * (sy[k] - y);
        for (int x = x0; x < x1; ++x) {
          const float d = (xs[x] - cx) * (xs[x] - cx) + dy2;
          const bool closer = d < best[x];
          best[x] = closer ? d : best[x];
          arg[x] = closer ? k : arg[x];
        }
      }
  }
};

struct Regions {
  std::vector<int32_t> id;      // region per pixel
  std::vector<uint16_t> label;  // class per region
  std::vector<int32_t> size;    // pixels per region
  std::vector<bool> piece;      // true: a piece of a split stuff region
};

// 4-connected components of equal (label, instance, stuff piece), by union-find over horizontal
// runs. `inst` may be empty; `pieces` null = no splitting.
Regions findRegions(const cv::Mat& lab, const cv::Mat& inst, PieceGrid* pieces) {
  const int w = lab.cols, h = lab.rows;
  struct Run {
    int y, x0, x1;  // pixels [x0, x1) of row y
    uint64_t key;   // label | instance << 16 | (piece + 1) << 32
  };
  std::vector<Run> runs;
  std::vector<int32_t> parent;
  const auto find = [&](int32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  std::vector<uint64_t> key(w);
  std::vector<int32_t> cell(w, 0);
  size_t prev_begin = 0, prev_end = 0;  // runs of the row above
  for (int y = 0; y < h; ++y) {
    const uint16_t* L = lab.ptr<uint16_t>(y);
    const uint16_t* I = inst.empty() ? nullptr : inst.ptr<uint16_t>(y);
    if (pieces) pieces->row(y, cell.data());
    for (int x = 0; x < w; ++x)
      key[x] = L[x] | (I ? uint64_t{I[x]} << 16 : 0) |
               (pieces && isStuff(L[x]) ? static_cast<uint64_t>(cell[x] + 1) << 32 : 0);
    const size_t cur_begin = runs.size();
    for (int x = 0; x < w;) {
      int e = x + 1;
      while (e < w && key[e] == key[x]) ++e;
      const auto self = static_cast<int32_t>(runs.size());
      runs.push_back({y, x, e, key[x]});
      parent.push_back(self);
      for (size_t p = prev_begin; p < prev_end && runs[p].x0 < e; ++p) {
        if (runs[p].x1 <= x || runs[p].key != key[x]) continue;
        const int32_t a = find(static_cast<int32_t>(p)), b = find(self);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
      while (prev_begin < prev_end && runs[prev_begin].x1 <= e) ++prev_begin;
      x = e;
    }
    prev_begin = cur_begin;
    prev_end = runs.size();
  }
  Regions r;
  r.id.resize(static_cast<size_t>(w) * h);
  std::vector<int32_t> compact(runs.size(), -1);
  for (size_t k = 0; k < runs.size(); ++k) {
    const Run& run = runs[k];
    int32_t& c = compact[find(static_cast<int32_t>(k))];
    if (c < 0) {
      c = static_cast<int32_t>(r.label.size());
      r.label.push_back(static_cast<uint16_t>(run.key & 0xFFFF));
      r.size.push_back(0);
      r.piece.push_back((run.key >> 32) != 0);
    }
    r.size[c] += run.x1 - run.x0;
    std::fill_n(r.id.begin() + static_cast<size_t>(run.y) * w + run.x0, run.x1 - run.x0, c);
  }
  return r;
}

// Stage 2: per-region class after confusions and misses.
std::vector<uint16_t> decideRegions(const Regions& r, int w, const SegmenterConfig& cfg,
                                    std::mt19937_64& rng, std::vector<uint8_t>& bleed) {
  const double s = cfg.strength;
  const size_t n = r.label.size();
  std::vector<uint16_t> conf(n);
  std::vector<int32_t> missed_slot(n, -1);
  int32_t num_missed = 0;
  bleed.assign(n, 0);
  for (size_t k = 0; k < n; ++k) {
    const uint16_t c = r.label[k];
    const double u_conf = uniform(rng), u_miss = uniform(rng), u_bleed = uniform(rng);
    conf[k] = c;
    if (c == lbl::kUnlabeled) continue;
    double acc = 0.0;
    for (const auto& e : cfg.confusions) {
      if (e.from != c) continue;
      acc += std::clamp(e.probability * s, 0.0, 1.0);
      if (u_conf < acc) {
        conf[k] = e.to;
        break;
      }
    }
    double keep = 1.0;  // probability of not being missed
    if (contains(cfg.thin_classes, c)) keep *= 1.0 - std::clamp(cfg.p_miss_thin * s, 0.0, 1.0);
    if (!r.piece[k] && r.size[k] < cfg.small_region_px)
      keep *= 1.0 - std::clamp(cfg.p_miss_small * s, 0.0, 1.0);
    if (u_miss >= keep) missed_slot[k] = num_missed++;
    if (isObject(conf[k]))
      bleed[k] =
          static_cast<uint8_t>(std::clamp(std::lround(u_bleed * 2.0 * cfg.bleed_px * s), 0l, 255l));
  }
  if (num_missed == 0) return conf;
  // A missed region takes the class of the neighbour it shares the longest border with.
  std::vector<std::vector<std::pair<uint16_t, int>>> contact(num_missed);
  const auto touch = [&](int32_t a, int32_t b) {
    if (missed_slot[a] < 0) return;
    auto& v = contact[missed_slot[a]];
    auto it = std::find_if(v.begin(), v.end(), [&](const auto& p) { return p.first == conf[b]; });
    if (it == v.end())
      v.emplace_back(conf[b], 1);
    else
      ++it->second;
  };
  const size_t h = r.id.size() / w;
  for (size_t y = 0; y < h; ++y)
    for (size_t x = 0; x < static_cast<size_t>(w); ++x) {
      const size_t i = y * w + x;
      const int32_t a = r.id[i];
      if (x + 1 < static_cast<size_t>(w) && r.id[i + 1] != a)
        touch(a, r.id[i + 1]), touch(r.id[i + 1], a);
      if (y + 1 < h && r.id[i + w] != a) touch(a, r.id[i + w]), touch(r.id[i + w], a);
    }
  std::vector<uint16_t> out = conf;
  for (size_t k = 0; k < n; ++k) {
    if (missed_slot[k] < 0) continue;
    const auto& v = contact[missed_slot[k]];
    std::pair<uint16_t, int> best{conf[k], 0};
    for (const auto& p : v)
      if (p.second > best.second || (p.second == best.second && p.first < best.first)) best = p;
    out[k] = best.first;
    if (!isObject(out[k])) bleed[k] = 0;
  }
  return out;
}

// Stage 3: multi-source breadth-first growth of object masks into non-object pixels; a front
// carries the number of pixels it may still grow.
void bleedObjects(cv::Mat& img, const Regions& r, const std::vector<uint8_t>& width) {
  const int w = img.cols, h = img.rows;
  uint16_t* P = img.ptr<uint16_t>();
  std::vector<std::pair<int32_t, uint8_t>> cur, next;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int32_t i = y * w + x;
      if (width[r.id[i]] == 0 || !isObject(P[i])) continue;
      if ((x > 0 && !isObject(P[i - 1])) || (x + 1 < w && !isObject(P[i + 1])) ||
          (y > 0 && !isObject(P[i - w])) || (y + 1 < h && !isObject(P[i + w])))
        cur.emplace_back(i, width[r.id[i]]);
    }
  while (!cur.empty()) {
    next.clear();
    for (const auto& [i, rem] : cur) {
      const int x = i % w, y = i / w;
      const int32_t nb[4] = {x > 0 ? i - 1 : -1, x + 1 < w ? i + 1 : -1, y > 0 ? i - w : -1,
                             y + 1 < h ? i + w : -1};
      for (int32_t j : nb) {
        if (j < 0 || isObject(P[j])) continue;
        P[j] = P[i];
        if (rem > 1) next.emplace_back(j, static_cast<uint8_t>(rem - 1));
      }
    }
    std::swap(cur, next);
  }
}

// Stage 4: nearest-neighbour resampling of img into out through a smooth random displacement
// field (a coarse grid of random offsets, interpolated with smoothstep weights).
void jitterBoundaries(const cv::Mat& img, cv::Mat& out, double amp, int scale,
                      std::mt19937_64& rng) {
  const int w = img.cols, h = img.rows, s = std::max(scale, 2), gw = w / s + 2, gh = h / s + 2;
  std::vector<float> gx(gw * gh), gy(gw * gh);
  for (int k = 0; k < gw * gh; ++k) {
    gx[k] = static_cast<float>((2.0 * uniform(rng) - 1.0) * amp);
    gy[k] = static_cast<float>((2.0 * uniform(rng) - 1.0) * amp);
  }
  const auto smooth = [s](int v) {
    const float t = static_cast<float>(v % s) / s;
    return t * t * (3.0f - 2.0f * t);
  };
  std::vector<float> tx(w), rx(gw), ry(gw);
  for (int x = 0; x < w; ++x) tx[x] = smooth(x);
  const int off = static_cast<int>(std::ceil(amp)) + 1;  // keeps truncation == rounding
  for (int y = 0; y < h; ++y) {
    const int cy = y / s;
    const float ty = smooth(y);
    for (int c = 0; c < gw; ++c) {  // interpolate between grid rows cy and cy + 1 first
      rx[c] = gx[cy * gw + c] + ty * (gx[(cy + 1) * gw + c] - gx[cy * gw + c]);
      ry[c] = gy[cy * gw + c] + ty * (gy[(cy + 1) * gw + c] - gy[cy * gw + c]);
    }
    uint16_t* dst = out.ptr<uint16_t>(y);
    for (int x = 0; x < w; ++x) {
      const int c = x / s;
      const float dx = rx[c] + tx[x] * (rx[c + 1] - rx[c]),
                  dy = ry[c] + tx[x] * (ry[c + 1] - ry[c]);
      const int sx = std::clamp(static_cast<int>(x + off + dx + 0.5f) - off, 0, w - 1);
      const int sy = std::clamp(static_cast<int>(y + off + dy + 0.5f) - off, 0, h - 1);
      dst[x] = img.ptr<uint16_t>(sy)[sx];
    }
  }
}

// Stage 5: Poisson number of filled ellipses of a plausible wrong class.
void addBlobs(cv::Mat& img, const SegmenterConfig& cfg, std::mt19937_64& rng) {
  const double lambda = std::max(0.0, cfg.blobs_per_image * cfg.strength);
  // Inverse-CDF sampling from one uniform: the count grows monotonically with lambda.
  const double u = uniform(rng);
  int n = 0;
  for (double p = std::exp(-lambda), cdf = p; u > cdf && n < 1000; cdf += p) p *= lambda / ++n;
  const int amin = std::max(1, cfg.blob_min_axis_px), amax = std::max(amin, cfg.blob_max_axis_px);
  for (int b = 0; b < n; ++b) {
    for (int attempt = 0; attempt < 4; ++attempt) {
      const int x = static_cast<int>(uniform(rng) * img.cols),
                y = static_cast<int>(uniform(rng) * img.rows);
      const int ax = amin + static_cast<int>(uniform(rng) * (amax - amin + 1)),
                ay = amin + static_cast<int>(uniform(rng) * (amax - amin + 1));
      const double angle = 180.0 * uniform(rng), u_class = uniform(rng);
      const uint16_t c = img.at<uint16_t>(y, x);
      if (c == lbl::kUnlabeled) continue;
      double total = 0.0;
      for (const auto& e : cfg.confusions)
        if (e.from == c) total += e.probability;
      uint16_t to = c;
      if (total > 0.0) {
        double acc = 0.0;
        for (const auto& e : cfg.confusions)
          if (e.from == c && u_class * total < (acc += e.probability)) {
            to = e.to;
            break;
          }
      } else {
        std::vector<uint16_t> pool;
        for (uint16_t l : cfg.blob_classes)
          if (l != c) pool.push_back(l);
        if (pool.empty()) break;
        to = pool[std::min(pool.size() - 1, static_cast<size_t>(u_class * pool.size()))];
      }
      cv::ellipse(img, cv::Point(x, y), cv::Size(ax, ay), angle, 0, 360, cv::Scalar(to),
                  cv::FILLED);
      break;
    }
  }
}

}  // namespace

cv::Mat simulateSegmenter(const cv::Mat& gt_labels, const cv::Mat& gt_instances,
                          const SegmenterConfig& config, uint64_t seed) {
  if (gt_labels.type() != CV_16UC1)
    throw std::invalid_argument("simulateSegmenter: gt_labels must be CV_16UC1");
  if (!gt_instances.empty() &&
      (gt_instances.type() != CV_16UC1 || gt_instances.size() != gt_labels.size()))
    throw std::invalid_argument(
        "simulateSegmenter: gt_instances must be empty or CV_16UC1 of the label image's size");
  cv::Mat base = gt_labels.clone();  // continuous
  if (config.strip_moving) {
    std::array<uint16_t, 260> to_static{};
    for (size_t l = 0; l < to_static.size(); ++l)
      to_static[l] = core::toStatic(static_cast<uint16_t>(l));
    uint16_t* B = base.ptr<uint16_t>();
    const size_t n = base.total();
    for (size_t i = 0; i < n; ++i)
      if (B[i] < to_static.size()) B[i] = to_static[B[i]];
  }
  if (config.strength <= 0.0 || base.empty()) return base;

  const int w = base.cols, h = base.rows;
  auto rng_pieces = stageRng(seed, 0), rng_regions = stageRng(seed, 1),
       rng_jitter = stageRng(seed, 2), rng_blobs = stageRng(seed, 3);
  std::optional<PieceGrid> pieces;
  if (config.stuff_piece_px > 0) pieces.emplace(config.stuff_piece_px, w, h, rng_pieces);
  const Regions regions = findRegions(base, gt_instances, pieces ? &*pieces : nullptr);
  std::vector<uint8_t> bleed;
  const std::vector<uint16_t> cls = decideRegions(regions, w, config, rng_regions, bleed);

  cv::Mat pred(base.size(), CV_16UC1);
  uint16_t* P = pred.ptr<uint16_t>();
  for (size_t i = 0; i < regions.id.size(); ++i) P[i] = cls[regions.id[i]];
  bleedObjects(pred, regions, bleed);
  const double amp = config.jitter_px * config.strength;
  if (amp > 0.0) {  // resample into `base`, no longer needed: one image allocation less
    jitterBoundaries(pred, base, amp, config.jitter_scale_px, rng_jitter);
    std::swap(pred, base);
  }
  addBlobs(pred, config, rng_blobs);
  return pred;
}

}  // namespace unilips::sim
