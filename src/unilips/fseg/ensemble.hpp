#pragma once
// f_seg, the image branch's pseudo-labelling ensemble (paper §3.2, docs/fseg.md), on in-memory
// TorchScript modules (fseg::loadEnsemble reads them from files):
//
//   1. the mask generator runs on the frame shrunk by `mask_downsample`; masks are scaled back,
//      overlaps go to the smaller mask, masks owning < `min_mask_pixels` pixels are dropped;
//   2. every closed-set segmenter labels the full frame; its class ids map to SemanticKITTI
//      through its label table;
//   3. per mask: the proposal list stacks the most frequent class of each segmenter inside the
//      mask (segmenter order), then the classes the captioner names on the `caption_crop_scale`
//      crop; each class once;
//   4. the image-text scorer ranks the proposals on the `tight_crop_scale` crop by cosine
//      similarity with their text embeddings; the best `top_k` form the shortlist (equal scores
//      keep proposal order);
//   5. the per-pixel scorer scores the shortlist on the `pixel_crop_scale` crop of the full-
//      resolution frame; each mask pixel votes for its best entry; the entry with the most
//      pixels labels the whole mask (equal counts: the higher-ranked entry);
//   6. pixels outside every mask take the closed-set vote (the SemanticKITTI id most segmenters
//      agree on; ties: the earliest segmenter).
// Optional roles degrade gracefully: no captioner -> closed-set proposals only; no image-text
// scorer -> the shortlist is the first top_k proposals; no per-pixel scorer, or a one-entry
// shortlist -> the mask takes the shortlist's first class.
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "unilips/fseg/captioner.hpp"
#include "unilips/fseg/closed_set_segmenter.hpp"
#include "unilips/fseg/config.hpp"
#include "unilips/fseg/image_text_scorer.hpp"
#include "unilips/fseg/mask_generator.hpp"
#include "unilips/fseg/pixel_scorer.hpp"
#include "unilips/fseg/vocabulary.hpp"

namespace unilips::fseg {

struct EnsembleModels {
  MaskGenerator mask_generator;                      // required
  std::vector<ClosedSetSegmenter> closed_set;        // at least one; order = tie priority
  std::optional<Captioner> captioner;                // optional
  std::optional<ImageTextScorer> image_text_scorer;  // optional
  cv::Mat text_embeddings;  // CV_32FC1 V x D, row i = vocabulary class i (with the scorer)
  std::optional<PixelScorer> pixel_scorer;  // optional
  cv::Mat pixel_text_embeddings;  // CV_32FC1 V x D', row i = vocabulary class i (with the scorer)
  Vocabulary vocabulary;
};

// What the ensemble decided for one mask (for tests, debugging and reports).
struct MaskDecision {
  int mask = -1;                    // index in the mask generator's output
  cv::Rect box;                     // bounding box of the pixels it owns, full resolution
  int pixels = 0;                   // pixels it owns
  std::vector<uint16_t> proposals;  // stacked candidates: closed-set first, then captioner
  std::vector<uint16_t> shortlist;  // top-k after re-ranking, best first
  std::vector<int> votes;           // pixels per shortlist entry (empty without a vote)
  uint16_t label = 0;               // SemanticKITTI id given to the mask's pixels
};

struct Segmentation {
  cv::Mat labels;                   // CV_16UC1 SemanticKITTI ids, 0 = unlabelled, the input's size
  cv::Mat owner;                    // CV_32SC1 owning mask per pixel, -1 = outside every mask
  std::vector<MaskDecision> masks;  // the labelled masks, in mask-generator order
};

class Ensemble {
 public:
  // Throws std::invalid_argument when a role is missing, the embedding tables do not have one
  // row per vocabulary class, a label table maps to a class the vocabulary lacks (when a scorer
  // is present) or the config is out of range (top_k < 1, scales < 1, mask_downsample < 1).
  // Sets LibTorch's thread count to config.num_threads (process-wide).
  Ensemble(EnsembleModels models, EnsembleConfig config);

  // bgr: CV_8UC3 (OpenCV order). Returns CV_16UC1 SemanticKITTI ids of the same size. Throws
  // std::invalid_argument on another type and ContractError when a module breaks its contract.
  cv::Mat segment(const cv::Mat& bgr) const { return segmentDetailed(bgr).labels; }
  Segmentation segmentDetailed(const cv::Mat& bgr) const;

  const EnsembleConfig& config() const { return config_; }
  const EnsembleModels& models() const { return models_; }

 private:
  MaskDecision decide(const cv::Mat& rgb, const cv::Mat& owner, int mask, const cv::Rect& box,
                      const std::vector<cv::Mat>& class_ids) const;

  EnsembleModels models_;
  EnsembleConfig config_;
};

}  // namespace unilips::fseg
