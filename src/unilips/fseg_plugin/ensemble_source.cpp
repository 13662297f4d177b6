// The f_seg plugin: the ensemble (fseg::loadEnsemble) as the pipeline's label source, in a
// shared module that the pipeline loads only when labels2d.source is ensemble
// (pipeline::loadEnsembleSource). Its one exported symbol is the entry point below.
#include <exception>
#include <memory>
#include <stdexcept>

#include "unilips/fseg/ensemble.hpp"
#include "unilips/fseg/loader.hpp"
#include "unilips/io/error.hpp"
#include "unilips/pipeline/label_source.hpp"

namespace unilips::fseg_plugin {
namespace {

// The ensemble on the log's images (BGR from io::Sequence::image).
class EnsembleLabelSource : public pipeline::LabelSource {
 public:
  EnsembleLabelSource(fseg::Ensemble ensemble, const io::Sequence& seq)
      : ensemble_(std::move(ensemble)), seq_(seq) {}
  std::string describe() const override { return "f_seg ensemble"; }
  cv::Mat labels(std::size_t camera, std::size_t frame) const override {
    const cv::Mat bgr = seq_.image(camera, frame);  // throws InputError naming the image
    const core::Camera& cam = seq_.cameras().at(camera);
    if (bgr.cols != cam.width || bgr.rows != cam.height)
      throw io::InputError(seq_.root(), cam.name + " image " + seq_.frameName(frame) + " is " +
                                            std::to_string(bgr.cols) + "x" +
                                            std::to_string(bgr.rows) + ", the calibration says " +
                                            std::to_string(cam.width) + "x" +
                                            std::to_string(cam.height));
    return ensemble_.segment(bgr);
  }
  bool computed() const override { return true; }

 private:
  fseg::Ensemble ensemble_;
  const io::Sequence& seq_;
};

}  // namespace
}  // namespace unilips::fseg_plugin

extern "C" __attribute__((visibility("default"))) unilips::pipeline::LabelSource*
unilips_fseg_label_source(const unilips::pipeline::LabelSourceConfig& config,
                          const unilips::io::Sequence& seq, unilips::pipeline::PluginError& error) {
  using Kind = unilips::pipeline::PluginError::Kind;
  try {
    if (seq.cameras().empty())
      throw unilips::io::InputError(seq.root(),
                                    "labels2d.source is ensemble but the log has no cameras");
    return new unilips::fseg_plugin::EnsembleLabelSource(
        unilips::fseg::loadEnsemble(config.ensemble_files, config.ensemble), seq);
  } catch (const unilips::io::InputError& e) {
    error = {Kind::input, e.path(), e.problem()};
  } catch (const std::invalid_argument& e) {
    error = {Kind::invalid_argument, {}, e.what()};
  } catch (const std::exception& e) {
    error = {Kind::runtime, {}, e.what()};
  }
  return nullptr;
}
