// loadEnsemble reads every file, and each bad file (missing, not TorchScript, breaking its
// contract, embeddings of the wrong size) is an io::InputError naming that file.
#include <gtest/gtest.h>

#include <fstream>

#include "fixtures.hpp"
#include "unilips/core/labels.hpp"
#include "unilips/fseg/loader.hpp"
#include "unilips/fseg/script_module.hpp"
#include "unilips/io/error.hpp"

using namespace unilips;
using namespace unilips::fseg;
namespace fs = std::filesystem;

namespace {

struct Files {
  fs::path dir;
  EnsembleFiles files;
};

// A complete, valid set: 2-class vocabulary (car, vegetation), one segmenter, all roles.
Files validFiles(const std::string& name) {
  Files f;
  f.dir = fixtures::tempDir(name);
  fixtures::Palette p;
  p.add({220, 20, 20}, 0);
  p.add({20, 180, 20}, 1);
  std::ofstream(f.dir / "vocabulary.yaml")
      << "classes:\n"
         "  - {semantickitti: car, prompt: a car, words: [car]}\n"
         "  - {semantickitti: 70, prompt: trees, words: [tree]}\n";
  std::ofstream(f.dir / "table.yaml") << "name: t\nfallback: car\nclasses:\n"
                                         "  - {id: 0, name: red, semantickitti: car}\n"
                                         "  - {id: 1, name: green, semantickitti: vegetation}\n";
  fixtures::saveMaskGenerator(f.dir / "masks.pt", p, 0.5f, 2, 1, 1);
  fixtures::saveSegmenter(f.dir / "seg.pt", p);
  fixtures::saveCaptioner(f.dir / "cap.pt", p, {"car", "tree"}, 0.2f);
  fixtures::saveImageTextScorer(f.dir / "clip.pt", p, 2);
  fixtures::savePixelScorer(f.dir / "clipseg.pt", p, 2);
  fixtures::saveTensor(f.dir / "text.pt", cv::Mat::eye(2, 2, CV_32FC1));
  f.files.mask_generator = f.dir / "masks.pt";
  f.files.closed_set = {{f.dir / "seg.pt", f.dir / "table.yaml"}};
  f.files.captioner = f.dir / "cap.pt";
  f.files.image_text_scorer = f.dir / "clip.pt";
  f.files.text_embeddings = f.dir / "text.pt";
  f.files.pixel_scorer = f.dir / "clipseg.pt";
  f.files.vocabulary = f.dir / "vocabulary.yaml";
  return f;
}

// Expects loadEnsemble to throw io::InputError whose path is `bad`.
void expectErrorNaming(const EnsembleFiles& files, const fs::path& bad) {
  try {
    loadEnsemble(files, {});
    ADD_FAILURE() << "no error for " << bad;
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.path(), bad) << e.what();
  }
}

}  // namespace

TEST(Loader, LoadsAValidSetAndSetsTheThreadCount) {
  const auto f = validFiles("loader_ok");
  EnsembleConfig config;
  config.num_threads = 1;
  const Ensemble e = loadEnsemble(f.files, config);
  EXPECT_EQ(torchThreads(), 1);
  EXPECT_EQ(e.models().closed_set.size(), 1u);
  EXPECT_EQ(e.models().text_embeddings.rows, 2);
  EXPECT_EQ(e.models().pixel_text_embeddings.rows, 2);  // defaults to text_embeddings
  config.num_threads = 2;
  loadEnsemble(f.files, config);
  EXPECT_EQ(torchThreads(), 2);
}

TEST(Loader, EachBadFileIsNamed) {
  const auto f = validFiles("loader_bad");
  auto files = f.files;
  files.captioner = f.dir / "missing.pt";
  expectErrorNaming(files, f.dir / "missing.pt");

  std::ofstream(f.dir / "garbage.pt") << "not a zip archive";
  files = f.files;
  files.pixel_scorer = f.dir / "garbage.pt";
  expectErrorNaming(files, f.dir / "garbage.pt");

  fixtures::saveModule(f.dir / "wrong_shape.pt", R"JIT(
def forward(self, x: Tensor) -> Tensor:
    return torch.zeros([2, 3])
)JIT");
  files = f.files;
  files.mask_generator = f.dir / "wrong_shape.pt";
  expectErrorNaming(files, f.dir / "wrong_shape.pt");
  files = f.files;
  files.closed_set[0].model = f.dir / "wrong_shape.pt";
  expectErrorNaming(files, f.dir / "wrong_shape.pt");

  // An image embedding of 3 entries against 2-column text embeddings.
  fixtures::saveModule(f.dir / "clip3.pt", R"JIT(
def forward(self, x: Tensor) -> Tensor:
    return torch.ones([1, 3])
)JIT");
  files = f.files;
  files.image_text_scorer = f.dir / "clip3.pt";
  expectErrorNaming(files, f.dir / "clip3.pt");

  fixtures::saveTensor(f.dir / "text3.pt", cv::Mat::eye(3, 2, CV_32FC1));  // 3 rows, 2 classes
  files = f.files;
  files.text_embeddings = f.dir / "text3.pt";
  expectErrorNaming(files, f.dir / "text3.pt");

  // A table mapping to a class the vocabulary lacks (road).
  std::ofstream(f.dir / "road.yaml") << "classes:\n  - {id: 0, name: r, semantickitti: road}\n";
  files = f.files;
  files.closed_set[0].label_table = f.dir / "road.yaml";
  expectErrorNaming(files, f.dir / "road.yaml");
}
