// `unilips eval --pred DIR --gt DIR`: every metric of src/unilips/eval on a prediction folder in
// the standard formats (see src/unilips/scoring/evaluate.hpp for the layout).
#include <fmt/format.h>

#include "commands.hpp"
#include "unilips/io/atomic_file.hpp"

namespace unilips::app {

int runEval(const std::filesystem::path& pred, const std::filesystem::path& gt,
            const scoring::EvalOptions& options, const std::filesystem::path& out_json) {
  const scoring::EvalResult result = scoring::evaluateFolder(pred, gt, options);
  fmt::print("unilips eval: {} against {}\n\n{}", pred.string(), gt.string(),
             scoring::formatTable(result));
  if (!out_json.empty()) {
    io::writeTextAtomic(out_json, result.toJson());
    fmt::print("\nwrote {}\n", out_json.string());
  }
  return 0;
}

}  // namespace unilips::app
