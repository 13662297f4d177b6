#pragma once
// Small text-parsing helpers shared by the readers of KITTI's plain-text files.
#include <string_view>
#include <vector>

namespace unilips::io {

// Parses whitespace-separated numbers into out; false if any token is not a finite number.
bool parseNumbers(std::string_view text, std::vector<double>& out);

// True when the line holds only whitespace.
bool isBlank(std::string_view line);

}  // namespace unilips::io
