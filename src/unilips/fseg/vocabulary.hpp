#pragma once
// The ensemble's open vocabulary (config/fseg/vocabulary.yaml, read by fseg::readVocabulary):
// the classes the image-text and per-pixel scorers choose from, one per SemanticKITTI id, each
// with the text prompt its embeddings were computed from, and a synonym table that turns the
// captioner's words into those classes. Row i of every text-embedding table is classes()[i].
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace unilips::fseg {

struct VocabularyClass {
  uint16_t semantickitti = 0;  // SemanticKITTI id (0 = unlabelled, e.g. the sky)
  std::string prompt;          // text the embeddings were computed from, e.g. "a photo of a car"
};

class Vocabulary {
 public:
  Vocabulary() = default;
  // words: lower-case word or phrase (up to 3 words, single spaces) -> SemanticKITTI id of one of
  // `classes`. Throws std::invalid_argument on a repeated class id, an unknown SemanticKITTI id,
  // an empty prompt, a word mapping to a class not in `classes`, or a malformed word.
  Vocabulary(std::vector<VocabularyClass> classes,
             std::vector<std::pair<std::string, uint16_t>> words);

  const std::vector<VocabularyClass>& classes() const { return classes_; }
  std::size_t size() const { return classes_.size(); }
  // Row of a class in the text-embedding tables, -1 when the vocabulary lacks it.
  int rowOf(uint16_t semantickitti) const;

  // The classes a caption or word list names, in order of first mention, each once. The text is
  // lower-cased and split at every character that is not a letter; at each position the longest
  // phrase (3, 2, then 1 words) in the synonym table wins; a word absent from the table is tried
  // once more without a trailing "s" (plural). Unknown words are skipped.
  std::vector<uint16_t> classesIn(const std::string& text) const;

 private:
  std::vector<VocabularyClass> classes_;
  std::unordered_map<std::string, uint16_t> words_;
  std::unordered_map<uint16_t, int> rows_;
};

}  // namespace unilips::fseg
