#include "fixtures.hpp"

#include <torch/csrc/jit/serialization/pickle.h>
#include <torch/script.h>
#include <unistd.h>

#include <fstream>
#include <system_error>
#include <vector>

namespace unilips::fseg::fixtures {
namespace fs = std::filesystem;
namespace {

// feat(): the shading-tolerant colour features; near(): per pixel the nearest entry and its
// squared feature distance.
const char* kColourHelpers = R"JIT(
def feat(self, x: Tensor) -> Tensor:
    s = x.sum(0, keepdim=True)
    return torch.cat([2.0 * x / (s + 0.05), s / 3.0], 0)
def dist(self, x: Tensor) -> Tensor:
    f = self.feat(x[0])
    q = self.feat(self.protos.t().unsqueeze(2))
    return ((f.unsqueeze(0) - q.permute(1, 0, 2).unsqueeze(3)) ** 2).sum(1)
def values(self, x: Tensor) -> Tensor:
    d = self.dist(x)
    idx = d.argmin(0)
    return self.proto_value.index_select(0, idx.reshape(-1)).reshape(idx.shape)
)JIT";

torch::jit::Module colourModule(const Palette& p) {
  torch::jit::Module m("Fixture");
  auto protos = torch::empty({static_cast<int64_t>(p.rgb.size()), 3});
  for (std::size_t i = 0; i < p.rgb.size(); ++i)
    for (int c = 0; c < 3; ++c) protos[i][c] = p.rgb[i][c] / 255.0f;
  m.register_buffer("protos", protos);
  m.register_buffer("proto_value", torch::tensor(p.value, torch::kInt64));
  m.define(kColourHelpers);
  return m;
}

}  // namespace

void saveSegmenter(const fs::path& path, const Palette& p, bool logits, int num_classes) {
  auto m = colourModule(p);
  if (logits)
    m.define(R"JIT(
def forward(self, x: Tensor) -> Tensor:
    v = self.values(x)
    c = torch.arange()JIT" +
             std::to_string(num_classes) + R"JIT().reshape(-1, 1, 1)
    return (v.unsqueeze(0) == c).unsqueeze(0).float()
)JIT");
  else
    m.define(R"JIT(
def forward(self, x: Tensor) -> Tensor:
    return self.values(x).unsqueeze(0)
)JIT");
  m.save(path.string());
}

void saveMaskGenerator(const fs::path& path, const Palette& p, float max_dist, int clusters,
                       int tiles_x, int tiles_y) {
  auto m = colourModule(p);
  const std::string n = std::to_string(clusters * tiles_x * tiles_y);
  m.define(R"JIT(
def forward(self, x: Tensor) -> Tensor:
    d = self.dist(x)
    dmin = d.min(0)[0]
    v = self.values(x)
    h = x.size(2)
    w = x.size(3)
    ty = (torch.arange(h).reshape(-1, 1) * )JIT" +
           std::to_string(tiles_y) + R"JIT() // h
    tx = (torch.arange(w).reshape(1, -1) * )JIT" +
           std::to_string(tiles_x) + R"JIT() // w
    ids = v * )JIT" +
           std::to_string(tiles_x * tiles_y) + R"JIT( + ty * )JIT" + std::to_string(tiles_x) +
           R"JIT( + tx
    masks = ids.unsqueeze(0) == torch.arange()JIT" +
           n + R"JIT().reshape(-1, 1, 1)
    return masks.float() * (dmin < )JIT" +
           std::to_string(max_dist) + R"JIT().float().unsqueeze(0)
)JIT");
  m.save(path.string());
}

void saveCaptioner(const fs::path& path, const Palette& p, const std::vector<std::string>& words,
                   float min_share) {
  auto m = colourModule(p);
  std::string list = "[";
  for (const auto& w : words) list += "\"" + w + "\", ";
  list += "]";
  m.define(R"JIT(
def forward(self, x: Tensor) -> List[str]:
    names = )JIT" +
           list + R"JIT(
    v = self.values(x).reshape(-1)
    counts = torch.bincount(v, minlength=len(names))
    order = torch.argsort(counts, descending=True)
    out: List[str] = []
    for i in range(len(names)):
        k = int(order[i].item())
        if float(counts[k].item()) >= )JIT" +
           std::to_string(min_share) + R"JIT( * v.numel() and int(counts[k].item()) > 0:
            out.append(names[k])
    return out
)JIT");
  m.save(path.string());
}

void saveImageTextScorer(const fs::path& path, const Palette& p, int dims) {
  auto m = colourModule(p);
  m.define(R"JIT(
def forward(self, x: Tensor) -> Tensor:
    v = self.values(x).reshape(-1)
    h = torch.bincount(v, minlength=)JIT" +
           std::to_string(dims) + R"JIT().float()
    return (h / v.numel()).unsqueeze(0)
)JIT");
  m.save(path.string());
}

void savePixelScorer(const fs::path& path, const Palette& p, int dims) {
  auto m = colourModule(p);
  m.define(R"JIT(
def forward(self, x: Tensor, text: Tensor) -> Tensor:
    d = self.dist(x)
    h = x.size(2)
    w = x.size(3)
    s = torch.full([)JIT" +
           std::to_string(dims) +
           R"JIT(, h, w], -1.0e4)
    for v in range()JIT" +
           std::to_string(dims) + R"JIT():
        sel = self.proto_value == v
        if bool(sel.any()):
            s[v] = -(d[sel].min(0)[0])
    return torch.matmul(text, s.reshape(s.size(0), -1)).reshape(-1, h, w)
)JIT");
  m.save(path.string());
}

void saveModule(const fs::path& path, const std::string& source) {
  torch::jit::Module m("Fixture");
  m.define(source);
  m.save(path.string());
}

void saveTensor(const fs::path& path, const cv::Mat& mat) {
  CV_Assert(mat.type() == CV_32FC1);
  cv::Mat c = mat.clone();
  const auto t = torch::from_blob(c.data, {c.rows, c.cols}, torch::kFloat32).clone();
  const std::vector<char> bytes = torch::jit::pickle_save(t);
  std::ofstream(path, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

namespace {
// The folders tempDir made, removed when the test program ends.
struct TempDirs {
  std::vector<fs::path> made;
  ~TempDirs() {
    std::error_code ec;
    for (const fs::path& p : made) fs::remove_all(p, ec);
  }
};
}  // namespace

fs::path tempDir(const std::string& name) {
  static TempDirs dirs;
  const fs::path p =
      fs::temp_directory_path() / ("unilips_fseg_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  dirs.made.push_back(p);
  return p;
}

}  // namespace unilips::fseg::fixtures
