#include "unilips/fseg/ensemble.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "unilips/fseg/masks.hpp"
#include "unilips/fseg/proposals.hpp"
#include "unilips/fseg/rerank.hpp"
#include "unilips/fseg/vote.hpp"

namespace unilips::fseg {
namespace {

void requireRows(const cv::Mat& table, const Vocabulary& vocabulary, const char* what) {
  if (table.type() != CV_32FC1 || table.rows != static_cast<int>(vocabulary.size()) ||
      table.cols < 1)
    throw std::invalid_argument(std::string("ensemble: ") + what + " must be CV_32FC1 with " +
                                std::to_string(vocabulary.size()) +
                                " rows (one per vocabulary class), got " +
                                std::to_string(table.rows) + " x " + std::to_string(table.cols));
}

// Rows of `table` for `classes` (all in the vocabulary), as one K x D matrix.
cv::Mat rowsFor(const cv::Mat& table, const Vocabulary& vocabulary,
                const std::vector<uint16_t>& classes) {
  cv::Mat out(static_cast<int>(classes.size()), table.cols, CV_32FC1);
  for (std::size_t k = 0; k < classes.size(); ++k)
    table.row(vocabulary.rowOf(classes[k])).copyTo(out.row(static_cast<int>(k)));
  return out;
}

}  // namespace

Ensemble::Ensemble(EnsembleModels models, EnsembleConfig config)
    : models_(std::move(models)), config_(config) {
  if (models_.mask_generator.module().empty())
    throw std::invalid_argument("ensemble: no mask generator");
  if (models_.closed_set.empty()) throw std::invalid_argument("ensemble: no closed-set segmenter");
  for (const auto& s : models_.closed_set)
    if (s.module().empty()) throw std::invalid_argument("ensemble: closed-set segmenter missing");
  if (config_.top_k < 1 || config_.mask_downsample < 1 || config_.tight_crop_scale < 1.0 ||
      config_.caption_crop_scale < 1.0 || config_.pixel_crop_scale < 1.0 ||
      config_.min_crop_px < 1 || config_.min_mask_pixels < 1)
    throw std::invalid_argument(
        "ensemble: need top_k >= 1, crop scales >= 1, mask_downsample >= 1, min_crop_px >= 1, "
        "min_mask_pixels >= 1");
  if (models_.image_text_scorer)
    requireRows(models_.text_embeddings, models_.vocabulary, "text_embeddings");
  if (models_.pixel_scorer)
    requireRows(models_.pixel_text_embeddings, models_.vocabulary, "pixel_text_embeddings");
  if (models_.image_text_scorer || models_.pixel_scorer) {
    for (const auto& s : models_.closed_set) {
      std::vector<uint16_t> targets{s.table().fallback()};
      for (const auto& e : s.table().entries()) targets.push_back(e.semantickitti);
      for (uint16_t id : targets)
        if (models_.vocabulary.rowOf(id) < 0)
          throw std::invalid_argument("ensemble: label table " + s.table().name() + " maps to " +
                                      std::to_string(id) + ", which the vocabulary lacks");
    }
  }
  setTorchThreads(config_.num_threads);
}

MaskDecision Ensemble::decide(const cv::Mat& rgb, const cv::Mat& owner, int mask,
                              const cv::Rect& box, const std::vector<cv::Mat>& class_ids) const {
  const cv::Size size = rgb.size();
  MaskDecision d;
  d.mask = mask;
  d.box = box;
  std::vector<uint16_t> closed;
  for (std::size_t i = 0; i < class_ids.size(); ++i)
    if (const auto id = mostFrequentId(class_ids[i], owner, mask, box))
      closed.push_back(models_.closed_set[i].table().map(static_cast<uint32_t>(*id)));
  std::vector<uint16_t> caption;
  if (models_.captioner) {
    const cv::Rect c = scaledBox(box, config_.caption_crop_scale, config_.min_crop_px, size);
    caption = models_.vocabulary.classesIn(models_.captioner->caption(rgb(c)));
  }
  d.proposals = stackProposals(closed, caption);
  if (models_.image_text_scorer && d.proposals.size() > 1) {
    const cv::Rect c = scaledBox(box, config_.tight_crop_scale, config_.min_crop_px, size);
    const auto scores =
        cosineScores(models_.image_text_scorer->embed(rgb(c)),
                     rowsFor(models_.text_embeddings, models_.vocabulary, d.proposals));
    for (int k : topK(scores, config_.top_k)) d.shortlist.push_back(d.proposals[k]);
  } else {
    d.shortlist.assign(
        d.proposals.begin(),
        d.proposals.begin() + std::min<std::size_t>(d.proposals.size(), config_.top_k));
  }
  if (d.shortlist.empty()) return d;  // a mask always has closed-set proposals; defensive
  d.label = d.shortlist.front();
  if (models_.pixel_scorer && d.shortlist.size() > 1) {
    const cv::Rect c = scaledBox(box, config_.pixel_crop_scale, config_.min_crop_px, size);
    const cv::Mat best = models_.pixel_scorer->bestPrompt(
        rgb(c), rowsFor(models_.pixel_text_embeddings, models_.vocabulary, d.shortlist));
    const MaskVote v = voteInMask(best, owner(c), mask, static_cast<int>(d.shortlist.size()));
    d.votes = v.counts;
    if (v.winner >= 0) d.label = d.shortlist[v.winner];
  }
  return d;
}

Segmentation Ensemble::segmentDetailed(const cv::Mat& bgr) const {
  if (bgr.type() != CV_8UC3 || bgr.empty())
    throw std::invalid_argument("ensemble: expected a non-empty CV_8UC3 BGR image");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  const cv::Size size = rgb.size();

  cv::Mat small = rgb;
  if (config_.mask_downsample > 1)
    cv::resize(rgb, small,
               cv::Size(std::max(1, size.width / config_.mask_downsample),
                        std::max(1, size.height / config_.mask_downsample)),
               0, 0, cv::INTER_AREA);
  std::vector<cv::Mat> masks = models_.mask_generator.generate(small);
  if (small.size() != size)
    for (auto& m : masks) cv::resize(m, m, size, 0, 0, cv::INTER_NEAREST);
  const MaskRegions regions = resolveMasks(masks, size, config_.min_mask_pixels);

  std::vector<cv::Mat> class_ids, semantic;
  for (const auto& s : models_.closed_set) {
    class_ids.push_back(s.classIds(rgb));
    semantic.push_back(s.toSemanticKitti(class_ids.back()));
  }

  Segmentation out;
  out.labels = closedSetVote(semantic);
  out.owner = regions.owner;
  for (int m = 0; m < static_cast<int>(masks.size()); ++m) {
    if (regions.pixels[m] == 0) continue;
    MaskDecision d = decide(rgb, regions.owner, m, regions.boxes[m], class_ids);
    d.pixels = regions.pixels[m];
    const cv::Rect& b = d.box;
    for (int v = b.y; v < b.y + b.height; ++v) {
      const int* o = regions.owner.ptr<int>(v);
      uint16_t* l = out.labels.ptr<uint16_t>(v);
      for (int u = b.x; u < b.x + b.width; ++u)
        if (o[u] == m) l[u] = d.label;
    }
    out.masks.push_back(std::move(d));
  }
  return out;
}

}  // namespace unilips::fseg
