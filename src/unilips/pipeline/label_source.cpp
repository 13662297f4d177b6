#include "unilips/pipeline/label_source.hpp"

#include <stdexcept>

#include "unilips/image/label_image.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/image_png.hpp"
#include "unilips/io/label_table_file.hpp"

namespace unilips::pipeline {
namespace fs = std::filesystem;

FolderLabelSource::FolderLabelSource(fs::path folder, core::LabelTable table,
                                     const io::Sequence& seq)
    : folder_(std::move(folder)), table_(std::move(table)), seq_(seq) {
  if (!fs::is_directory(folder_)) throw io::InputError(folder_, "label-map folder not found");
  bool any = false;
  for (const auto& cam : seq_.cameras()) any = any || fs::is_directory(folder_ / cam.name);
  if (!any)
    throw io::InputError(folder_, "has no sub-folder named after a camera of the log (expected " +
                                      (seq_.cameras().empty() ? std::string("none: the log has no "
                                                                            "cameras")
                                                              : seq_.cameras()[0].name) +
                                      "/<frame>.png)");
}

std::string FolderLabelSource::describe() const {
  return "folder " + folder_.string() + " (" + table_.name() + " ids)";
}

cv::Mat FolderLabelSource::labels(std::size_t camera, std::size_t frame) const {
  const core::Camera& cam = seq_.cameras().at(camera);
  const fs::path path = folder_ / cam.name / (seq_.frameName(frame) + ".png");
  if (!fs::exists(path)) return {};
  const cv::Mat raw = io::readGreyPng(path);  // 8- or 16-bit greyscale, else InputError
  if (raw.cols != cam.width || raw.rows != cam.height)
    throw io::InputError(path, "is " + std::to_string(raw.cols) + "x" + std::to_string(raw.rows) +
                                   " but camera " + cam.name + " is " + std::to_string(cam.width) +
                                   "x" + std::to_string(cam.height));
  return image::mapLabelImage(raw, table_);
}

std::unique_ptr<LabelSource> makeLabelSource(const LabelSourceConfig& config,
                                             const io::Sequence& seq) {
  const fs::path simulated = seq.root() / "seg2d";
  if (config.source == "none") return nullptr;
  if (config.source == "auto") {
    if (!fs::is_directory(simulated) || seq.cameras().empty()) return nullptr;
    return std::make_unique<FolderLabelSource>(simulated, core::LabelTable::semanticKitti(), seq);
  }
  if (config.source == "simulator")
    return std::make_unique<FolderLabelSource>(simulated, core::LabelTable::semanticKitti(), seq);
  if (config.source == "folder") {
    if (config.folder.empty())
      throw std::invalid_argument("labels2d.source is folder but labels2d.folder is not set");
    const fs::path& folder = config.folder;
    core::LabelTable table =
        config.table.empty() ? core::LabelTable::semanticKitti() : io::readLabelTable(config.table);
    return std::make_unique<FolderLabelSource>(folder, std::move(table), seq);
  }
  if (config.source == "ensemble") {
    const auto& f = config.ensemble_files;
    if (f.mask_generator.empty() || f.closed_set.empty() || f.vocabulary.empty())
      throw std::invalid_argument(
          "labels2d.source is ensemble but the config's fseg: section does not name "
          "mask_generator, closed_set and vocabulary (see config/default.yaml, docs/fseg.md)");
    return loadEnsembleSource(config, seq);
  }
  throw std::invalid_argument("labels2d.source: unknown source '" + config.source +
                              "' (auto, folder, simulator, ensemble or none)");
}

}  // namespace unilips::pipeline
