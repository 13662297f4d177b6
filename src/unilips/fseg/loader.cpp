#include "unilips/fseg/loader.hpp"

#include <torch/csrc/jit/serialization/pickle.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <iterator>

#include "unilips/core/labels.hpp"
#include "unilips/fseg/script_module_impl.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/label_table_file.hpp"

namespace unilips::fseg {
namespace fs = std::filesystem;
namespace {

void requireFile(const fs::path& path, const char* what) {
  if (path.empty()) throw io::InputError(path, std::string(what) + ": no file given");
  if (!fs::is_regular_file(path)) throw io::InputError(path, std::string(what) + " not found");
}

uint16_t classId(const YAML::Node& node, const fs::path& path, const std::string& where) {
  const auto text = node.as<std::string>();
  if (const auto id = core::parseLabel(text)) return *id;
  throw io::InputError(path, where + ": '" + text + "' is not a SemanticKITTI id or class name");
}

// A probe frame: a colour gradient, so that modules see varied pixels.
cv::Mat probeImage() {
  cv::Mat rgb(48, 64, CV_8UC3);
  for (int v = 0; v < rgb.rows; ++v)
    for (int u = 0; u < rgb.cols; ++u)
      rgb.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uint8_t>(u * 4), static_cast<uint8_t>(v * 5),
                                          static_cast<uint8_t>(128));
  return rgb;
}

template <typename F>
void probe(const fs::path& path, F&& f) {
  try {
    f();
  } catch (const ContractError& e) {
    throw io::InputError(path, std::string("breaks its contract: ") + e.what());
  } catch (const c10::Error& e) {
    throw io::InputError(path, std::string("breaks its contract: ") + e.what_without_backtrace());
  }
}

}  // namespace

ScriptModule loadScriptModule(const fs::path& path) {
  requireFile(path, "TorchScript module");
  auto impl = std::make_shared<ScriptModule::Impl>();
  try {
    impl->module = torch::jit::load(path.string(), torch::kCPU);
  } catch (const c10::Error& e) {
    throw io::InputError(path,
                         std::string("not a TorchScript module: ") + e.what_without_backtrace());
  }
  impl->module.eval();
  if (!impl->module.find_method("forward"))
    throw io::InputError(path, "TorchScript module has no forward()");
  impl->origin = path.string();
  return ScriptModule(std::move(impl));
}

Vocabulary readVocabulary(const fs::path& path) {
  requireFile(path, "vocabulary");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    throw io::InputError(path, std::string("not valid YAML: ") + e.what());
  }
  if (!root.IsMap() || !root["classes"] || !root["classes"].IsSequence())
    throw io::InputError(path, "expected a map with a 'classes' list");
  std::vector<VocabularyClass> classes;
  std::vector<std::pair<std::string, uint16_t>> words;
  std::size_t i = 0;
  try {
    for (const auto& c : root["classes"]) {
      const std::string where = "classes[" + std::to_string(i++) + "]";
      if (!c.IsMap() || !c["semantickitti"] || !c["prompt"])
        throw io::InputError(path, where + ": needs 'semantickitti' and 'prompt'");
      VocabularyClass vc{classId(c["semantickitti"], path, where), c["prompt"].as<std::string>()};
      if (c["words"]) {
        if (!c["words"].IsSequence()) throw io::InputError(path, where + ": 'words' is not a list");
        for (const auto& w : c["words"]) words.emplace_back(w.as<std::string>(), vc.semantickitti);
      }
      classes.push_back(std::move(vc));
    }
    return Vocabulary(std::move(classes), std::move(words));
  } catch (const YAML::Exception& e) {
    throw io::InputError(path, std::string("malformed entry: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw io::InputError(path, e.what());
  }
}

cv::Mat readTextEmbeddings(const fs::path& path) {
  requireFile(path, "text embeddings");
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  torch::Tensor t;
  try {
    const c10::IValue v = torch::jit::pickle_load(bytes);
    if (!v.isTensor()) throw io::InputError(path, "holds " + v.tagKind() + ", not a tensor");
    t = v.toTensor();
  } catch (const c10::Error& e) {
    throw io::InputError(path,
                         std::string("not a tensor file (torch.save / torch::pickle_save): ") +
                             e.what_without_backtrace());
  }
  if (!t.is_floating_point() || t.dim() != 2 || t.size(0) < 1 || t.size(1) < 1)
    throw io::InputError(path, "expected a float tensor [V, D], got " + detail::describe(t));
  t = t.to(torch::kFloat32).contiguous();
  return cv::Mat(static_cast<int>(t.size(0)), static_cast<int>(t.size(1)), CV_32FC1,
                 t.data_ptr<float>())
      .clone();
}

Ensemble loadEnsemble(const EnsembleFiles& files, const EnsembleConfig& config) {
  setTorchThreads(config.num_threads);
  EnsembleModels m;
  m.vocabulary = readVocabulary(files.vocabulary);
  const cv::Mat rgb = probeImage();
  const auto vocabularyRows = [&](const cv::Mat& table, const fs::path& path) {
    if (table.rows != static_cast<int>(m.vocabulary.size()))
      throw io::InputError(path, std::to_string(table.rows) + " rows, but the vocabulary (" +
                                     files.vocabulary.string() + ") has " +
                                     std::to_string(m.vocabulary.size()) + " classes");
  };

  m.mask_generator = MaskGenerator(loadScriptModule(files.mask_generator));
  probe(files.mask_generator, [&] { m.mask_generator.generate(rgb); });

  if (files.closed_set.empty())
    throw io::InputError(files.mask_generator, "ensemble: no closed-set segmenter given");
  const bool scored = !files.image_text_scorer.empty() || !files.pixel_scorer.empty();
  for (const auto& f : files.closed_set) {
    ClosedSetSegmenter s(loadScriptModule(f.model), io::readLabelTable(f.label_table));
    probe(f.model, [&] { s.classIds(rgb); });
    if (scored) {
      std::vector<uint16_t> targets{s.table().fallback()};
      for (const auto& e : s.table().entries()) targets.push_back(e.semantickitti);
      for (uint16_t id : targets)
        if (m.vocabulary.rowOf(id) < 0)
          throw io::InputError(f.label_table, "maps to " + std::string(core::labelName(id)) + " (" +
                                                  std::to_string(id) + "), which the vocabulary " +
                                                  files.vocabulary.string() + " lacks");
    }
    m.closed_set.push_back(std::move(s));
  }

  if (!files.captioner.empty()) {
    m.captioner = Captioner(loadScriptModule(files.captioner));
    probe(files.captioner, [&] { m.captioner->caption(rgb); });
  }
  if (!files.image_text_scorer.empty()) {
    m.image_text_scorer = ImageTextScorer(loadScriptModule(files.image_text_scorer));
    m.text_embeddings = readTextEmbeddings(files.text_embeddings);
    vocabularyRows(m.text_embeddings, files.text_embeddings);
    probe(files.image_text_scorer, [&] {
      const auto e = m.image_text_scorer->embed(rgb);
      if (static_cast<int>(e.size()) != m.text_embeddings.cols)
        throw ContractError("image embedding has " + std::to_string(e.size()) +
                            " entries, the text embeddings (" + files.text_embeddings.string() +
                            ") " + std::to_string(m.text_embeddings.cols));
    });
  }
  if (!files.pixel_scorer.empty()) {
    m.pixel_scorer = PixelScorer(loadScriptModule(files.pixel_scorer));
    const fs::path text =
        files.pixel_text_embeddings.empty() ? files.text_embeddings : files.pixel_text_embeddings;
    m.pixel_text_embeddings = readTextEmbeddings(text);
    vocabularyRows(m.pixel_text_embeddings, text);
    probe(files.pixel_scorer, [&] {
      m.pixel_scorer->bestPrompt(
          rgb, m.pixel_text_embeddings.rowRange(0, std::min(2, m.pixel_text_embeddings.rows)));
    });
  }
  try {
    return Ensemble(std::move(m), config);
  } catch (const std::invalid_argument& e) {
    throw io::InputError(files.vocabulary, e.what());
  }
}

}  // namespace unilips::fseg
