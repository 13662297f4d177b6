#pragma once
// Reads the f_seg ensemble from files: TorchScript modules (torch.jit.save / Module::save), the
// label tables of the closed-set segmenters (config/label_tables/*.yaml), the vocabulary
// (config/fseg/vocabulary.yaml) and the text-embedding tables. Every problem becomes an
// io::InputError naming the file.
//
// Vocabulary YAML (one entry per class; row i of the text-embedding tables = classes[i]):
//
//   classes:
//     - semantickitti: car            # SemanticKITTI id or class name, each once; 0 allowed
//       prompt: "a photo of a car"    # the text its embeddings were computed from
//       words: [car, cars, sedan, suv, taxi]   # captioner words/phrases naming it (optional)
#include <filesystem>
#include <opencv2/core.hpp>
#include <vector>

#include "unilips/fseg/config.hpp"
#include "unilips/fseg/ensemble.hpp"
#include "unilips/fseg/script_module.hpp"
#include "unilips/fseg/vocabulary.hpp"

namespace unilips::fseg {

// A TorchScript module file. Throws io::InputError when missing or not loadable.
ScriptModule loadScriptModule(const std::filesystem::path& path);
// The vocabulary YAML above. Throws io::InputError on a missing or malformed file.
Vocabulary readVocabulary(const std::filesystem::path& path);
// A float tensor [V, D] saved with torch.save (Python) or torch::pickle_save (C++), as a
// CV_32FC1 V x D matrix. Throws io::InputError on a missing file or another content.
cv::Mat readTextEmbeddings(const std::filesystem::path& path);

// Loads every file, checks each module against its contract on a small probe image (64 x 48,
// so the modules must accept any size), checks that the embedding tables have one row per
// vocabulary class and that every label table maps into the vocabulary, sets LibTorch's
// thread count, and builds the ensemble. Throws io::InputError naming the offending file.
Ensemble loadEnsemble(const EnsembleFiles& files, const EnsembleConfig& config);

}  // namespace unilips::fseg
