#include "unilips/pipeline/fusion_stage.hpp"

#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <optional>

#include "unilips/core/labels.hpp"
#include "unilips/fusion/map_index.hpp"
#include "unilips/fusion/short_lived.hpp"
#include "unilips/pipeline/frame_file.hpp"
#include "unilips/pipeline/frame_stream.hpp"
#include "unilips/pipeline/memory.hpp"
#include "unilips/pipeline/timing.hpp"

namespace unilips::pipeline {
namespace {

// Scores one scan's labels against the truth, over all points and over those in view (points
// the lifting saw: a non-zero lifted label, or a zero one inside an image -- the image stage
// marks both in `in_view`).
void score(const std::vector<uint16_t>& pred, const std::vector<uint32_t>& gt,
           const std::vector<uint8_t>& in_view, eval::ConfusionMatrix& all,
           eval::ConfusionMatrix& view) {
  for (std::size_t k = 0; k < pred.size(); ++k) {
    const auto truth = static_cast<uint16_t>(gt[k] & 0xFFFFu);
    all.add(pred[k], truth);
    if (!in_view.empty() && in_view[k]) view.add(pred[k], truth);
  }
}

// Each scan's nearest map points, from the search to their three readers: in memory, or in a
// temporary file so that 8 bytes per scan point of the whole log are not held at once.
class MatchStore {
 public:
  MatchStore(std::size_t scans, const std::filesystem::path& file) {
    if (file.empty())
      memory_.resize(scans);
    else
      file_ = std::make_unique<FrameFile>(file);
  }
  ~MatchStore() {
    if (file_) file_->remove();
  }
  void put(std::size_t i, fusion::ScanMatches matches) {
    radius_m_ = matches.radius_m;  // one radius for every scan
    if (file_)
      file_->put(i, matches.match);
    else
      memory_[i] = std::move(matches);
  }
  fusion::ScanMatches get(std::size_t i) const {
    if (!file_) return memory_[i];
    fusion::ScanMatches m;
    m.radius_m = radius_m_;
    m.match = file_->get<fusion::ScanMatches::Match>(i);
    return m;
  }
  // In memory: frees scan i's matches (its last reader is done).
  void release(std::size_t i) {
    if (!file_) fusion::ScanMatches().match.swap(memory_[i].match);
  }

 private:
  std::vector<fusion::ScanMatches> memory_;
  std::unique_ptr<FrameFile> file_;
  float radius_m_ = 0.f;
};

}  // namespace

FusionStageResult runFusion(const io::Sequence& seq, const core::ScanSource& scans,
                            const std::vector<Eigen::Isometry3d>& poses,
                            const mapping::StaticMap& map, const ImageStageResult& image,
                            const FusionStageConfig& config, const MappingStageConfig& scoring,
                            const Progress& progress, const std::filesystem::path& work_dir) {
  FusionStageResult r;
  const std::size_t n = scans.size();
  r.has_semantics = image.ran;
  // M's index, freed during Algorithm 1 and before the refined map is scored (both build their
  // own). `index` stays bound to it: a rebuild takes the same storage.
  // Its cells are 0.5 m: most of its queries are the matching's, within 1 m (the IWU's
  // else-branch). Over the 1000-frame drive's 8.2 M map points (every 20th scan's points as the
  // queries, one thread) they took about 15 % less time than with 0.3 m cells, and queries
  // within 0.15 and 0.2 m (the per-scan outputs') slightly less too; the index holds 162 MB
  // instead of 214 (632 k cells instead of 1.46 M). Every query is exact whatever the cell.
  constexpr float kMapCellM = 0.5f;
  std::optional<fusion::MapIndex> map_index(std::in_place, map.points, kMapCellM);
  const fusion::MapIndex& index = *map_index;
  constexpr std::size_t kInFlight = 4;  // frames at once (frame_stream.hpp)
  // perFrame(i) for every frame, in parallel; afterFrame(i) then, in frame order.
  const auto inOrder = [&](const char* stage, const auto& perFrame, const auto& afterFrame) {
    if (progress) progress(stage, 0, static_cast<int>(n));
    streamFrames(n, kInFlight, perFrame, [&](std::size_t i) {
      afterFrame(i);
      if (progress) progress(stage, static_cast<int>(i + 1), static_cast<int>(n));
    });
  };
  const auto nothingAfter = [](std::size_t) {};

  // Every scan point's nearest point of M, found once for the accumulation, f_IWU and the
  // per-scan outputs (each takes the match within its own radius; counted in the IWU time).
  auto t0 = Clock::now();
  const float match_radius_m =
      std::max({fusion::StaticProbability::searchRadius(config.iwu),
                static_cast<float>(config.accumulation.max_correspondence_m),
                static_cast<float>(config.semantics.correspondence_m),
                static_cast<float>(config.moving.no_correspondence_m)});
  MatchStore matches(n, work_dir.empty() ? work_dir : work_dir / "matches.tmp");
  tbb::task_arena arena(config.iwu.num_threads > 0 ? config.iwu.num_threads
                                                   : tbb::task_arena::automatic);
  arena.execute([&] {
    inOrder(
        "matching",
        [&](std::size_t i) {
          matches.put(
              i, fusion::matchScan(index, *scans.scan(i), poses[i].cast<float>(), match_radius_m));
        },
        nothingAfter);
  });
  const double match_s = secondsSince(t0);

  double iwu_s = match_s;
  // When each map point was matched within the IWU's radius, for the short-lived rule below.
  const bool judge_short_lived =
      config.short_lived.max_observations > 0 && map.observations.size() == map.points.size();
  std::optional<fusion::ObservationWindow> short_lived;
  const auto in_radius_m = static_cast<float>(config.iwu.correspondence_m);
  {  // the IWU state is freed before the outputs
    // Accumulation (§3.3): label-count pairs and movable / non-movable counts per map point.
    // f_IWU reads the counts once, as its per-point confidence: the counts (4 bytes per map
    // point and 24 per voted one) are freed before its state is allocated.
    std::optional<fusion::StaticProbability> iwu;
    std::vector<float> confidences;
    {
      t0 = Clock::now();
      fusion::LabelAccumulator accumulator(index, map.points.size(), config.accumulation);
      if (r.has_semantics && config.accumulate)
        for (std::size_t i = 0; i < n; ++i)
          accumulator.addScan(image.lifted.get(i), matches.get(i));  // the scan is not read
      r.map_labels = accumulator.labels();
      r.accumulate_s = secondsSince(t0);
      t0 = Clock::now();
      confidences = fusion::iwuConfidences(accumulator, config.iwu);
      iwu_s += secondsSince(t0);
    }
    releaseFreedMemory();  // the label counts

    // Algorithm 1 over the map, before f_IWU (which reads the counts' confidences, not the
    // labels; nothing before the short-lived rules reads the propagated labels). It walks a grid
    // of its own, cells of the propagation radius: faster than reading the neighbours through
    // M's index (whose cells hold several of the walk's, whose neighbours then need sorting
    // into the walk's order), and its index is freed before the IWU state is allocated.
    // M's index is not read until f_IWU: it makes way for the walk's (162 and 180 MB at 8 M map
    // points; together they would hold the run's highest peak) and is built again after, the
    // build counted in the propagation's time.
    t0 = Clock::now();
    if (r.has_semantics && config.accumulate && config.propagate) {
      map_index.reset();
      releaseFreedMemory();
      r.map_labels = fusion::propagate(map.points, r.map_labels, config.propagation);
      releaseFreedMemory();  // the walk's index
      map_index.emplace(map.points, kMapCellM);
    }
    r.propagate_s = secondsSince(t0);

    t0 = Clock::now();
    iwu.emplace(map.points, index, std::move(confidences), config.iwu);
    if (judge_short_lived) short_lived.emplace(map.points.size());
    iwu_s += secondsSince(t0);

    // f_IWU over all scans -> M_refined.
    t0 = Clock::now();
    for (std::size_t i = 0; i < n; ++i) {
      if (progress) progress("iwu", static_cast<int>(i), static_cast<int>(n));
      const fusion::ScanMatches scan_matches = matches.get(i);
      iwu->addScan(*scans.scan(i), poses[i], scan_matches);
      if (short_lived) short_lived->addScan(static_cast<uint32_t>(i), scan_matches, in_radius_m);
    }
    if (progress) progress("iwu", static_cast<int>(n), static_cast<int>(n));
    r.static_probability = iwu->probability();
    r.in_refined = iwu->isStatic();
    iwu_s += secondsSince(t0);
  }
  releaseFreedMemory();  // the IWU state

  // Ours: short-lived movable points leave M_refined (reads the propagated labels).
  t0 = Clock::now();
  if (map.observations.size() == map.points.size()) {
    fusion::dropShortLivedMovable(r.map_labels, map.observations,
                                  config.drop_movable_max_observations, r.in_refined);
  } else {  // a map without counts (built elsewhere): each point counts as seen by none
    fusion::dropShortLivedMovable(r.map_labels, std::vector<uint32_t>(map.points.size(), 0),
                                  config.drop_movable_max_observations, r.in_refined);
  }
  if (short_lived) {  // ours: unlabelled trails, observed only for a moment
    std::vector<double> scan_times_s(n);
    for (std::size_t i = 0; i < n; ++i) scan_times_s[i] = seq.frameTime(i);
    r.dropped_short_lived = fusion::dropShortLivedUnlabelled(
        map.points, index, r.map_labels, map.observations, *short_lived, scan_times_s,
        config.short_lived, r.in_refined);
    short_lived.reset();
  }
  r.refined_points =
      static_cast<std::size_t>(std::count(r.in_refined.begin(), r.in_refined.end(), 1));
  r.iwu_s = iwu_s + secondsSince(t0);

  // Outputs per scan (§3.4), scored against the truth when the log has labels. M_refined is
  // read through M's index and the matches, its points flagged (its labels are theirs in M).
  t0 = Clock::now();
  const bool from_map = r.has_semantics && config.accumulate;
  const std::vector<uint16_t> no_labels;
  if (!work_dir.empty()) {
    r.labels = ScanValues<uint16_t>::onDisk(work_dir, "fusion_labels");
    r.moving = ScanValues<uint8_t>::onDisk(work_dir, "fusion_moving");
  }
  r.labels.resize(n);
  r.moving.resize(n);
  // A frame's outputs, until they are scored and stored.
  struct FrameOut {
    std::vector<uint16_t> propagated, labels;
    std::vector<uint8_t> moving;
    decltype(seq.labels(0)) gt;    // the truth, when the log has it
    std::vector<uint8_t> in_view;  // with the truth and semantics: the lifting's view flags
  };
  std::vector<FrameOut> slots(kInFlight);  // frame i's: slot i % kInFlight
  // Frames are independent: in parallel (the map index is read-only).
  const auto frameOutputs = [&](std::size_t i) {
    const auto scan = scans.scan(i);
    const std::vector<uint16_t> lifted = r.has_semantics ? image.lifted.get(i) : no_labels;
    outputs::MapReadout read = outputs::readOffMaps(
        *scan, poses[i], index, matches.get(i), r.in_refined, from_map ? &r.map_labels : nullptr,
        from_map ? lifted : no_labels, config.semantics, config.moving.no_correspondence_m);
    matches.release(i);
    FrameOut& o = slots[i % kInFlight];
    if (from_map) {  // per-scan semantics: off the propagated map M and off M_refined
      o.propagated = std::move(read.propagated);
      o.labels = std::move(read.refined);
    } else if (r.has_semantics) {
      o.propagated = o.labels = lifted;  // ablation: the scan's own labels
    } else {
      o.propagated.assign(scan->size(), 0);
      o.labels.assign(scan->size(), 0);
    }
    o.moving = outputs::movingFromCandidates(*scan, read.candidate, config.moving);
    outputs::labelMovingPoints(*scan, o.moving, o.labels, config.moving);
    // The truth is read here too, in parallel; a skipped frame (no points) is not checked.
    o.gt = o.moving.empty() ? std::nullopt : seq.labels(i);
    if (o.gt && o.gt->size() != o.moving.size()) o.gt.reset();
    o.in_view = o.gt && r.has_semantics ? image.in_view.get(i) : std::vector<uint8_t>{};
  };
  // Scored in frame order, then stored (the propagated labels are not kept).
  const auto scoreFrame = [&](std::size_t i) {
    FrameOut o = std::move(slots[i % kInFlight]);
    if (o.gt) {
      r.has_scores = true;
      if (r.has_semantics) {
        score(o.propagated, *o.gt, o.in_view, r.propagated_all, r.propagated_in_view);
        score(o.labels, *o.gt, o.in_view, r.final_all, r.final_in_view);
      }
      r.mos.addFlags(o.moving, *o.gt);
    }
    r.labels.set(i, std::move(o.labels));
    r.moving.set(i, std::move(o.moving));
  };
  inOrder("outputs", frameOutputs, scoreFrame);
  r.outputs_s = secondsSince(t0);
  map_index.reset();
  releaseFreedMemory();  // M's index, the matches and the frames' outputs
  std::vector<Eigen::Vector3f> refined_points;
  refined_points.reserve(r.refined_points);
  for (std::size_t m = 0; m < map.points.size(); ++m)
    if (r.in_refined[m]) refined_points.push_back(map.points[m]);
  r.map_scores =
      scoreMap(seq, scans, poses, refined_points, scoring, r.has_map_scores, r.parked_kept_pct);
  return r;
}

}  // namespace unilips::pipeline
