#include "unilips/fseg/vocabulary.hpp"

#include <cctype>
#include <stdexcept>

#include "unilips/core/labels.hpp"
#include "unilips/fseg/proposals.hpp"

namespace unilips::fseg {
namespace {

std::vector<std::string> splitWords(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalpha(c)) {
      cur.push_back(static_cast<char>(std::tolower(c)));
    } else if (!cur.empty()) {
      out.push_back(std::move(cur));
      cur.clear();
    }
  }
  if (!cur.empty()) out.push_back(std::move(cur));
  return out;
}

}  // namespace

Vocabulary::Vocabulary(std::vector<VocabularyClass> classes,
                       std::vector<std::pair<std::string, uint16_t>> words)
    : classes_(std::move(classes)) {
  for (std::size_t i = 0; i < classes_.size(); ++i) {
    const auto& c = classes_[i];
    if (c.semantickitti != 0 && !core::isKnownLabel(c.semantickitti))
      throw std::invalid_argument("vocabulary: " + std::to_string(c.semantickitti) +
                                  " is not a SemanticKITTI id");
    if (c.prompt.empty())
      throw std::invalid_argument("vocabulary: class " + std::to_string(c.semantickitti) +
                                  " has an empty prompt");
    if (!rows_.emplace(c.semantickitti, static_cast<int>(i)).second)
      throw std::invalid_argument("vocabulary: class " + std::to_string(c.semantickitti) +
                                  " appears twice");
  }
  for (auto& [word, id] : words) {
    const auto parts = splitWords(word);
    std::string joined;
    for (const auto& p : parts) joined += (joined.empty() ? "" : " ") + p;
    if (parts.empty() || parts.size() > 3 || joined != word)
      throw std::invalid_argument("vocabulary: word '" + word +
                                  "' must be 1 to 3 lower-case words of letters, single spaces");
    if (rowOf(id) < 0)
      throw std::invalid_argument("vocabulary: word '" + word + "' maps to " + std::to_string(id) +
                                  ", which is not a vocabulary class");
    if (!words_.emplace(word, id).second)
      throw std::invalid_argument("vocabulary: word '" + word + "' appears twice");
  }
}

int Vocabulary::rowOf(uint16_t semantickitti) const {
  const auto it = rows_.find(semantickitti);
  return it == rows_.end() ? -1 : it->second;
}

std::vector<uint16_t> Vocabulary::classesIn(const std::string& text) const {
  const auto w = splitWords(text);
  std::vector<uint16_t> out;
  for (std::size_t i = 0; i < w.size();) {
    std::size_t used = 0;
    for (std::size_t n = std::min<std::size_t>(3, w.size() - i); n >= 1 && used == 0; --n) {
      std::string phrase = w[i];
      for (std::size_t j = 1; j < n; ++j) phrase += " " + w[i + j];
      auto it = words_.find(phrase);
      if (it == words_.end() && phrase.size() > 1 && phrase.back() == 's')
        it = words_.find(phrase.substr(0, phrase.size() - 1));
      if (it != words_.end()) appendUnique(out, it->second), used = n;
    }
    i += used > 0 ? used : 1;
  }
  return out;
}

}  // namespace unilips::fseg
