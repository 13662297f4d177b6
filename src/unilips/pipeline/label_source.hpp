#pragma once
// Where the 2D label maps L_t come from (§3.2), behind one interface:
//   folder     PNG label maps computed elsewhere, <folder>/<camera>/<frame>.png, 8- or 16-bit
//              class ids in any label space, mapped to SemanticKITTI by a label table;
//   ensemble   the f_seg ensemble (§3.2) run here on the log's camera images, from TorchScript
//              models (fseg::loadEnsemble; docs/fseg.md); its maps are written to OUT/seg2d.
//              It lives in a plugin (libunilips_fseg_plugin.so, see loadEnsembleSource), so
//              that LibTorch is loaded only by the runs that use it;
//   simulator  the simulated segmenter's maps that `unilips simulate` writes (INPUT/seg2d),
//              already SemanticKITTI ids;
//   auto       simulator when INPUT/seg2d exists, otherwise none;
//   none       no 2D labels: the lifting stage is skipped.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "unilips/core/label_table.hpp"
#include "unilips/fseg/config.hpp"
#include "unilips/io/sequence.hpp"

namespace unilips::pipeline {

struct LabelSourceConfig {
  std::string source = "auto";         // auto | folder | ensemble | simulator | none
  std::filesystem::path folder;        // folder source (the CLI resolves it from the config file)
  std::filesystem::path table;         // its label table YAML (empty: SemanticKITTI ids)
  fseg::EnsembleFiles ensemble_files;  // ensemble source: the models, tables, vocabulary
  fseg::EnsembleConfig ensemble;       // ... and its parameters
};

class LabelSource {
 public:
  virtual ~LabelSource() = default;
  virtual std::string describe() const = 0;  // for the log, e.g. "folder /data/seg (cityscapes)"
  // CV_16UC1 SemanticKITTI ids, the camera's size; empty when this frame has no label map.
  // Throws io::InputError on an unreadable map or one of the wrong size.
  virtual cv::Mat labels(std::size_t camera, std::size_t frame) const = 0;
  // True when the maps are computed here (not read from files): the stage then writes them.
  virtual bool computed() const { return false; }
  // True when labels() may be called from several threads at once (the stage then reads the
  // maps of several frames in parallel).
  virtual bool concurrent() const { return false; }
};

// Throws io::InputError (naming the folder or table) or std::invalid_argument (unknown source).
// Returns nullptr for "none", and for "auto" when the log has no label maps.
std::unique_ptr<LabelSource> makeLabelSource(const LabelSourceConfig& config,
                                             const io::Sequence& seq);

class FolderLabelSource : public LabelSource {
 public:
  FolderLabelSource(std::filesystem::path folder, core::LabelTable table, const io::Sequence& seq);
  std::string describe() const override;
  cv::Mat labels(std::size_t camera, std::size_t frame) const override;
  bool concurrent() const override { return true; }  // reads and decodes files only

 private:
  std::filesystem::path folder_;
  core::LabelTable table_;
  const io::Sequence& seq_;
};

// The ensemble source from the f_seg plugin (a shared module loaded on first use and kept for
// the process's life). The plugin is looked for at $UNILIPS_FSEG_PLUGIN when that is set, else
// beside the running executable, else where the build put it. Throws std::runtime_error when
// it cannot be loaded (naming the paths tried), and whatever the plugin reports: io::InputError
// naming a model, table or vocabulary file, std::invalid_argument on a bad configuration.
std::unique_ptr<LabelSource> loadEnsembleSource(const LabelSourceConfig& config,
                                                const io::Sequence& seq);

// The plugin's side of the call, for fseg_plugin/ (C linkage, looked up by kPluginEntry): the
// new source, or nullptr with `error` filled (exceptions do not cross the module boundary).
struct PluginError {
  enum class Kind { none, input, invalid_argument, runtime } kind = Kind::none;
  std::filesystem::path path;  // kind input: the file named
  std::string message;         // kind input: the problem; otherwise what()
};
using PluginEntry = LabelSource* (*)(const LabelSourceConfig&, const io::Sequence&, PluginError&);
inline constexpr const char* kPluginEntry = "unilips_fseg_label_source";

}  // namespace unilips::pipeline
