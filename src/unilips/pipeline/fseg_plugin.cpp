// loadEnsembleSource: the f_seg ensemble's label source from its plugin (label_source.hpp).
#include <dlfcn.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "unilips/io/error.hpp"
#include "unilips/pipeline/label_source.hpp"

namespace unilips::pipeline {
namespace fs = std::filesystem;
namespace {

constexpr const char* kPluginFile = "libunilips_fseg_plugin.so";

// Where the plugin may be, in the order tried.
std::vector<fs::path> pluginCandidates() {
  if (const char* env = std::getenv("UNILIPS_FSEG_PLUGIN"); env && *env) return {fs::path(env)};
  std::vector<fs::path> out;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) out.push_back(exe.parent_path() / kPluginFile);
#ifdef UNILIPS_FSEG_PLUGIN_PATH
  out.emplace_back(UNILIPS_FSEG_PLUGIN_PATH);
#endif
  return out;
}

// The plugin's entry point, from the first candidate that loads. A loaded plugin is kept for
// the process's life (its sources and LibTorch's threads may outlive any one caller) and is not
// loaded twice.
PluginEntry pluginEntry() {
  static std::mutex mutex;
  static std::map<fs::path, PluginEntry> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  std::string tried;
  for (const fs::path& path : pluginCandidates()) {
    if (const auto it = loaded.find(path); it != loaded.end()) return it->second;
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      tried += "\n  " + path.string() + ": not found";
      continue;
    }
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = ::dlerror();
      tried += "\n  " + path.string() + ": " + (why ? why : "cannot be loaded");
      continue;
    }
    if (void* symbol = ::dlsym(handle, kPluginEntry)) {
      const auto entry = reinterpret_cast<PluginEntry>(symbol);
      loaded.emplace(path, entry);
      return entry;
    }
    tried += "\n  " + path.string() + ": has no " + kPluginEntry;
    ::dlclose(handle);
  }
  throw std::runtime_error(
      "labels2d.source is ensemble, but the f_seg plugin (" + std::string(kPluginFile) +
      ", built with unilips) cannot be loaded; set UNILIPS_FSEG_PLUGIN to its path. Tried:" +
      tried);
}

}  // namespace

std::unique_ptr<LabelSource> loadEnsembleSource(const LabelSourceConfig& config,
                                                const io::Sequence& seq) {
  PluginError error;
  std::unique_ptr<LabelSource> source(pluginEntry()(config, seq, error));
  if (source) return source;
  switch (error.kind) {
    case PluginError::Kind::input:
      throw io::InputError(error.path, error.message);
    case PluginError::Kind::invalid_argument:
      throw std::invalid_argument(error.message);
    default:
      throw std::runtime_error(error.message.empty() ? "the f_seg plugin made no label source"
                                                     : error.message);
  }
}

}  // namespace unilips::pipeline
