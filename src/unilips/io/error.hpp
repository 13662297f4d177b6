#pragma once
// The one exception every reader throws on bad input: it names the file and the problem, so a
// user can fix the log without a debugger. what() = "<path>: <problem>".
#include <filesystem>
#include <stdexcept>
#include <string>

namespace unilips::io {

class InputError : public std::runtime_error {
 public:
  InputError(const std::filesystem::path& path, const std::string& problem);

  const std::filesystem::path& path() const { return path_; }
  const std::string& problem() const { return problem_; }

 private:
  std::filesystem::path path_;
  std::string problem_;
};

}  // namespace unilips::io
