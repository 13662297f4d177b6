#include "unilips/eval/semantic_reductions.hpp"

#include <stdexcept>
#include <utility>

namespace unilips::eval {
namespace {

using Groups = std::vector<std::pair<std::string, std::vector<std::string>>>;

int trainId(const std::string& name) {
  for (int c = 1; c < kNumTrainClasses; ++c)
    if (trainClassName(c) == name) return c;
  throw std::logic_error("semantic reduction: unknown training class " + name);
}

Reduction make(std::string name, const Groups& groups) {
  Reduction r;
  r.name = std::move(name);
  for (const auto& [group, members] : groups) {
    r.groups.push_back(group);
    for (const auto& m : members) r.group[trainId(m)] = static_cast<int>(r.groups.size());
  }
  return r;
}

}  // namespace

// Keep in step with config/semantic_reductions.yaml (tests/eval compares them).
const Reduction& classes11() {
  static const Reduction r =
      make("classes11", {{"car", {"car"}},
                         {"bicycle", {"bicycle", "bicyclist"}},
                         {"motorcycle", {"motorcycle", "motorcyclist"}},
                         {"other-vehicle", {"truck", "other-vehicle"}},
                         {"person", {"person"}},
                         {"road", {"road"}},
                         {"sidewalk", {"sidewalk"}},
                         {"other-ground", {"parking", "other-ground"}},
                         {"manmade", {"building", "fence", "pole", "traffic-sign"}},
                         {"vegetation", {"vegetation", "trunk"}},
                         {"terrain", {"terrain"}}});
  return r;
}

const Reduction& categories6() {
  static const Reduction r = make(
      "categories6", {{"flat", {"road", "parking", "sidewalk", "other-ground"}},
                      {"construction", {"building", "fence"}},
                      {"object", {"pole", "traffic-sign"}},
                      {"nature", {"vegetation", "trunk", "terrain"}},
                      {"human", {"person", "bicyclist", "motorcyclist"}},
                      {"vehicle", {"car", "bicycle", "motorcycle", "truck", "other-vehicle"}}});
  return r;
}

IoUResult computeReducedIoU(const ConfusionMatrix& cm, const Reduction& reduction) {
  const int G = static_cast<int>(reduction.groups.size());
  // Reduced matrix [pred group][truth group]; group 0 collects the ignored training ids.
  std::vector<std::vector<int64_t>> m(G + 1, std::vector<int64_t>(G + 1, 0));
  for (int p = 0; p < kNumTrainClasses; ++p)
    for (int g = 1; g < kNumTrainClasses; ++g)
      m[reduction.group[p]][reduction.group[g]] += cm.at(p, g);
  IoUResult r;
  double sum = 0;
  for (int g = 1; g <= G; ++g) {
    int64_t tp = m[g][g], fp = 0, fn = 0;
    for (int o = 0; o <= G; ++o) {
      if (o == g) continue;
      fp += o == 0 ? 0 : m[g][o];  // predicted g where the truth is ignored: not counted
      fn += m[o][g];               // truth g predicted otherwise (unlabelled included)
    }
    if (tp + fp + fn == 0) continue;
    r.defined[g] = true;
    r.iou_pct[g] = 100.0 * static_cast<double>(tp) / static_cast<double>(tp + fp + fn);
    sum += r.iou_pct[g];
    ++r.num_defined;
  }
  r.miou_pct = r.num_defined ? sum / r.num_defined : 0;
  return r;
}

}  // namespace unilips::eval
