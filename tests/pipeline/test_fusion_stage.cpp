// The fusion branch end to end on a short simulated drive (exact ground truth): propagation
// over the map must beat the lifted labels, the IWU must keep the static world (parked cars
// included), and the moving objects read off M_refined must match the truth.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "unilips/core/labels.hpp"
#include "unilips/io/label_file.hpp"
#include "unilips/io/ply.hpp"
#include "unilips/io/sequence.hpp"
#include "unilips/pipeline/run.hpp"
#include "unilips/sim/simulator.hpp"

using namespace unilips;
namespace fs = std::filesystem;

TEST(FusionStage, PropagationBeatsLiftingIwuKeepsTheStaticWorldMoversAreFound) {
  const fs::path base =
      fs::temp_directory_path() / ("unilips_fusion_" + std::to_string(::getpid()));
  sim::SimConfig c;
  c.frames = 20;
  c.world.seed = 2;
  c.world.traffic_density = 2;  // enough movers to score
  c.overwrite = true;
  sim::simulate(c, base / "drive");
  pipeline::runPipeline(base / "drive", base / "out", {});
  std::ifstream in(base / "out" / "metrics.json");
  const auto m = nlohmann::json::parse(in);
  for (const char* key : {"semantics.miou_lifted", "semantics.miou_propagated",
                          "semantics.miou_final", "semantics.cat_miou_final", "mos.iou", "map.sa",
                          "map.da", "map_init.sa", "runtime.fusion_s"})
    ASSERT_TRUE(m.contains(key)) << key;
  const double lifted = m["semantics.miou_lifted"], propagated = m["semantics.miou_propagated"];
  std::printf("mIoU lifted %.2f propagated %.2f final %.2f; MOS %.2f; SA %.2f DA %.2f\n", lifted,
              propagated, m["semantics.miou_final"].get<double>(), m["mos.iou"].get<double>(),
              m["map.sa"].get<double>(), m["map.da"].get<double>());
  EXPECT_GE(propagated, lifted + 3.0);  // measured: 57.6 vs 47.4
  EXPECT_GE(m["semantics.miou_final"].get<double>(), lifted + 3.0);
  EXPECT_GE(m["map.sa"].get<double>(), 98.0);                            // measured: 99.98
  EXPECT_GE(m["map.sa_parked"].get<double>(), 98.0);                     // parked cars stay
  EXPECT_GE(m["map.da"].get<double>(), m["map_init.da"].get<double>());  // never worse
  EXPECT_GE(m["mos.iou"].get<double>(), 75.0);                           // measured: 83.5

  // The files: final labels with moving-* ids where mos/ says moving, and M_refined.
  const auto seq = io::openSequence(base / "drive");
  const std::size_t n = seq->scan(10).size();
  const auto labels = io::readLabels(base / "out/labels/0000000010.label", n);
  const auto mos = io::readLabels(base / "out/mos/0000000010.label", n);
  std::size_t moving = 0;
  for (std::size_t k = 0; k < n; ++k) {
    ASSERT_TRUE(mos[k] == 9 || mos[k] == core::label::kMoving);
    ASSERT_EQ(mos[k] == core::label::kMoving, core::isMoving(core::semanticOf(labels[k]))) << k;
    moving += mos[k] == core::label::kMoving;
  }
  EXPECT_GT(moving, 100u);
  const io::PlyData refined = io::readPly(base / "out/map/refined.ply");
  ASSERT_NE(refined.field("label"), nullptr);
  ASSERT_NE(refined.field("static_probability"), nullptr);
  EXPECT_EQ(refined.xyz.size(), static_cast<std::size_t>(m["map_refined.points"].get<double>()));
  // M_refined's labels are static classes (movers are found per scan, never in the map).
  for (uint32_t l : refined.field("label")->u32)
    ASSERT_TRUE(l == 0 || (core::isKnownLabel(static_cast<uint16_t>(l)) &&
                           !core::isMoving(static_cast<uint16_t>(l))))
        << l;
  fs::remove_all(base);
}
