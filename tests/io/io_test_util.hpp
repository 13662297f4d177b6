#pragma once
// Helpers shared by the io tests: paths of the real recordings, a self-removing temp folder,
// and a catcher that returns an InputError's message.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "unilips/io/error.hpp"

namespace unilips::io::test {

namespace fs = std::filesystem;

inline fs::path dataDir() {
  return fs::path(UNILIPS_DATA_DIR);
}
inline fs::path rawDateDir() {
  return dataDir() / "kitti_raw" / "2011_09_26";
}
inline fs::path rawDrive() {
  return rawDateDir() / "2011_09_26_drive_0013_sync";
}
inline fs::path semanticKittiSeq() {
  return dataDir() / "semantickitti" / "sequences" / "00";
}

// A fresh folder under the system temp dir, removed with everything in it at scope exit.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string name = info ? std::string(info->name()) : "anon";
    path_ = fs::temp_directory_path() / ("unilips_io_" + std::to_string(::getpid()) + "_" +
                                         std::to_string(counter++) + "_" + name);
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

// Message of the InputError f throws; a test failure (and "") when it throws none.
inline std::string inputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an io::InputError";
  return "";
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Every file in dir (recursively), as paths relative to dir, for "nothing left behind" checks.
inline std::vector<std::string> listTree(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    names.push_back(fs::relative(e.path(), dir).string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace unilips::io::test
