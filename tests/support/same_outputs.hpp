#pragma once
// Test support: two `unilips run` folders hold the same outputs (every file but log.txt and
// state/, byte for byte; metrics.json compared without its runtime.* figures).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

namespace unilips::test {

inline std::string fileBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

inline void expectSameOutputs(const std::filesystem::path& a, const std::filesystem::path& b) {
  namespace fs = std::filesystem;
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    if (rel == "log.txt" || *rel.begin() == "state") continue;
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    ++files;
    if (rel == "metrics.json") {
      auto ma = nlohmann::json::parse(fileBytes(a / rel));
      auto mb = nlohmann::json::parse(fileBytes(b / rel));
      for (auto* m : {&ma, &mb})
        for (auto it = m->begin(); it != m->end();)
          it = it.key().rfind("runtime.", 0) == 0 ? m->erase(it) : std::next(it);
      EXPECT_EQ(ma, mb);
    } else {
      EXPECT_TRUE(fileBytes(a / rel) == fileBytes(b / rel)) << rel << " differs";
    }
  }
  EXPECT_GT(files, 50u);
}

}  // namespace unilips::test
