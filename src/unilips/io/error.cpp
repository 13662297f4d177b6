#include "unilips/io/error.hpp"

namespace unilips::io {

InputError::InputError(const std::filesystem::path& path, const std::string& problem)
    : std::runtime_error(path.string() + ": " + problem), path_(path), problem_(problem) {}

}  // namespace unilips::io
