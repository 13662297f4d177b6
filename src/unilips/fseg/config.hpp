#pragma once
// Parameters of the f_seg ensemble (paper §3.2, docs/fseg.md). Plain struct, in-class defaults,
// units in comments; YAML keys map 1:1 to the field names. The files of the ensemble are named
// here too, so that a caller can describe an ensemble without LibTorch's headers or library.
#include <filesystem>
#include <vector>

namespace unilips::fseg {

struct ClosedSetFiles {
  std::filesystem::path model;        // TorchScript, closed_set_segmenter.hpp contract
  std::filesystem::path label_table;  // io::readLabelTable YAML
};

struct EnsembleFiles {
  std::filesystem::path mask_generator;         // required
  std::vector<ClosedSetFiles> closed_set;       // at least one
  std::filesystem::path captioner;              // optional (empty: none)
  std::filesystem::path image_text_scorer;      // optional (empty: none)
  std::filesystem::path text_embeddings;        // required with image_text_scorer
  std::filesystem::path pixel_scorer;           // optional (empty: none)
  std::filesystem::path pixel_text_embeddings;  // empty: the same file as text_embeddings
  std::filesystem::path vocabulary;             // required
};

struct EnsembleConfig {
  // Shortlist length after the image-text scorer re-ranks the candidates (paper: k = 3).
  int top_k = 3;
  // Crops around a mask's bounding box, as a factor of the box's width and height, centred on
  // the box and clipped to the image (paper: 1.0x, 1.5x, 2.0x).
  double tight_crop_scale = 1.0;    // image-text scorer re-ranks on this crop
  double caption_crop_scale = 1.5;  // captioner proposes words on this crop
  double pixel_crop_scale = 2.0;    // per-pixel scorer, on the full-resolution image (ours: the
                                    // paper lists the 2.0x crop but names no user; we give it
                                    // the per-pixel scorer)
  int min_crop_px = 16;             // crops narrower or lower than this (pixels) are grown to it
  // The mask generator sees the frame shrunk by this integer factor (area interpolation);
  // its masks are scaled back with nearest neighbour. 1 = full resolution. Ours: 2.
  int mask_downsample = 2;
  // A mask must own at least this many full-resolution pixels (after overlaps are resolved,
  // smaller mask wins) to be labelled; its pixels otherwise take the closed-set vote. Ours: 64.
  int min_mask_pixels = 64;
  // LibTorch intra-op threads (at::set_num_threads). Process-wide: set when an Ensemble is
  // built. 0 leaves LibTorch's default.
  int num_threads = 2;
};

}  // namespace unilips::fseg
