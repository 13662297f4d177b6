// The `unilips eval` command itself on the hand-made log (fixtures.hpp) and hand-made
// predictions: the printed table, the --out JSON with the hand-computed figures, and a non-zero
// exit with the file named on bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fixtures.hpp"
#include "unilips/core/labels.hpp"

namespace unilips::scoring::test {
namespace {
namespace fs = std::filesystem;
using namespace core::label;

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs the CLI with args, stdout + stderr into `output`; returns the exit status.
int runCli(const std::string& args, std::string& output) {
  const fs::path log =
      fs::temp_directory_path() / ("unilips_scoring_cli_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd =
      std::string("'") + UNILIPS_CLI + "' " + args + " > '" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  output = readText(log);
  fs::remove(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(EvalCommand, HandMadePredictionsGiveTheHandComputedFigures) {
  const fs::path gt = writeHandLog(freshDir("cli_gt")), pred = freshDir("cli_pred");
  // Building predicted as vegetation: mIoU = (100 + 100 + 0 + 100/3) / 4 (test_hand_log.cpp).
  writeLabelFolder(pred / "labels", [](int, int k) {
    const uint16_t l = handLabel(k);
    return uint32_t{l == kBuilding ? kVegetation : l};
  });
  // MOS: the moving truth (64 points) with frame 3 point 10 missed: IoU = 63 / 64.
  writeLabelFolder(pred / "mos", [](int i, int k) {
    return uint32_t{(k == 10 || k == 11) && !(i == 3 && k == 10) ? kMoving : kMosStatic};
  });
  const fs::path out = pred / "eval.json";
  std::string text;
  ASSERT_EQ(runCli("eval --pred '" + pred.string() + "' --gt '" + gt.string() + "' --out '" +
                       out.string() + "'",
                   text),
            0)
      << text;
  EXPECT_NE(text.find("semantics.miou"), std::string::npos) << text;
  EXPECT_NE(text.find("58.3333"), std::string::npos) << text;
  const nlohmann::json m = nlohmann::json::parse(readText(out));
  EXPECT_NEAR(m.at("semantics.miou").get<double>(), (200.0 + 100.0 / 3) / 4, 1e-9);
  EXPECT_NEAR(m.at("mos.iou").get<double>(), 100.0 * 63 / 64, 1e-9);

  // Bad input (here a missing frame; test_errors.cpp has the others) -> exit 1, the frame and
  // folder named on stderr; --allow-missing scores the rest.
  fs::remove(pred / "labels" / "000004.label");
  EXPECT_EQ(runCli("eval --pred '" + pred.string() + "' --gt '" + gt.string() + "'", text), 1);
  EXPECT_NE(text.find("000004"), std::string::npos) << text;
  EXPECT_NE(text.find((pred / "labels").string()), std::string::npos) << text;
  EXPECT_EQ(runCli("eval --allow-missing --pred '" + pred.string() + "' --gt '" + gt.string() + "'",
                   text),
            0)
      << text;
  EXPECT_NE(text.find("1 frames with truth had no prediction"), std::string::npos) << text;
  fs::remove_all(gt);
  fs::remove_all(pred);
}

// Expects b[key_b] == a[key_a]: both null, or within tol (relative to max(1, |b|) when
// relative, else absolute).
void expectSame(const nlohmann::json& a, const std::string& key_a, const nlohmann::json& b,
                const std::string& key_b, double tol, bool relative = true) {
  ASSERT_TRUE(a.contains(key_a)) << key_a;
  ASSERT_TRUE(b.contains(key_b)) << key_b;
  if (a[key_a].is_null() || b[key_b].is_null()) {
    EXPECT_EQ(a[key_a].is_null(), b[key_b].is_null()) << key_a << " / " << key_b;
    return;
  }
  const double x = a[key_a].get<double>(), y = b[key_b].get<double>();
  EXPECT_NEAR(x, y, relative ? tol * std::max(1.0, std::abs(y)) : tol) << key_a << " / " << key_b;
}

TEST(EvalCommand, FiguresOfARunEqualItsMetricsJson) {
  // `unilips run` on the simulated drive, then `unilips eval` on its output folder: the same
  // eval functions over the same points give the same figures, key for key, except where noted.
  const fs::path& drive = simulatedDrive();
  const fs::path dir = freshDir("cli_run"), run = dir / "run";
  std::string text;
  ASSERT_EQ(runCli("run --input '" + drive.string() + "' --out '" + run.string() + "'", text), 0)
      << text;
  const std::string common = "eval --pred '" + run.string() + "' --gt '" + drive.string() + "'";
  ASSERT_EQ(runCli(common + " --out '" + (dir / "refined.json").string() + "'", text), 0) << text;
  ASSERT_EQ(runCli(common + " --poses poses/odometry.txt --out '" +
                       (dir / "odometry.json").string() + "'",
                   text),
            0)
      << text;
  const auto metrics = nlohmann::json::parse(readText(run / "metrics.json"));
  const auto refined = nlohmann::json::parse(readText(dir / "refined.json"));
  const auto odometry = nlohmann::json::parse(readText(dir / "odometry.json"));
  constexpr double kExact = 1e-12;
  // The run scores semantics in the camera view and over all points; eval over all points.
  expectSame(refined, "semantics.miou", metrics, "semantics.miou_final_all", kExact);
  // poses/refined.txt is the run's mapping.*, poses/odometry.txt its odometry.*.
  for (const char* k : {"t_rel_pct", "ate_m", "final_drift_pct"})
    expectSame(refined, std::string("odometry.") + k, metrics, std::string("mapping.") + k, kExact);
  for (const char* k : {"t_rel_pct", "r_rel_deg_per_m", "ate_m", "final_drift_pct"})
    expectSame(odometry, std::string("odometry.") + k, metrics, std::string("odometry.") + k,
               kExact);
  int same_key = 0;
  for (const auto& [k, v] : refined.items()) {
    if (!metrics.contains(k) || k.starts_with("odometry.")) continue;
    ++same_key;
    // The run scores its float depth maps, eval their PNGs (1/256 m steps): every pixel within
    // 1/512 m, so MAE and RMSE too.
    const bool png = k.starts_with("depth.mae") || k.starts_with("depth.rmse");
    expectSame(refined, k, metrics, k, png ? 1.0 / 512 : kExact, !png);
  }
  for (const char* k : {"mos.iou", "mos_init.iou", "boxes.map", "boxes.nds", "depth.mae_0_80",
                        "depth.density_ratio", "map.sa", "map.da", "map_init.sa"})
    EXPECT_TRUE(refined.contains(k) && metrics.contains(k)) << k;
  EXPECT_GE(same_key, 30);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace unilips::scoring::test
