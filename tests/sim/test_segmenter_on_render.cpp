// The simulated 2D segmenter, applied to the simulator's own rendered label images, scores a
// pixel mIoU inside the configured band (the paper's f_seg accuracy), and the band moves with
// the strength setting.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "sim_fixture.hpp"
#include "unilips/eval/semantic.hpp"
#include "unilips/sim/camera_render.hpp"

using namespace unilips;
using sim::testing::SimFixture;

namespace {

constexpr double kBandLow = 55.0, kBandHigh = 65.0;  // % pixel mIoU at the default strength

const std::vector<sim::CameraImages>& renders() {
  static const std::vector<sim::CameraImages> images = [] {
    auto& f = SimFixture::get();
    const core::Camera cam = sim::rigCamera();
    std::vector<sim::CameraImages> out;
    for (int frame : {0, 5, 10, 15, 20, 25}) {
      const double t = frame / f.lidar.rate_hz + 0.05;
      f.caster->setTime(t);
      out.push_back(sim::renderCamera(
          *f.caster, cam, f.T_world_lidar(t) * cam.T_cam_lidar.inverse(), f.lidar.max_range_m));
    }
    return out;
  }();
  return images;
}

double pooledMiou(double strength) {
  sim::SegmenterConfig cfg;
  cfg.strength = strength;
  eval::ConfusionMatrix cm;
  int k = 0;
  for (const auto& img : renders())
    cm.addImages(sim::simulateSegmenter(img.labels, img.instances, cfg, 100 + k++), img.labels);
  const auto r = eval::computeIoU(cm);
  if (std::getenv("UNILIPS_VERBOSE")) {
    for (int c = 1; c < 20; ++c)
      if (r.defined[c])
        std::printf("  %-14s %5.1f\n", std::string(eval::trainClassName(c)).c_str(), r.iou_pct[c]);
  }
  return r.miou_pct;
}

}  // namespace

TEST(SegmenterOnRender, DefaultStrengthInBandAndBandMovesWithStrength) {
  const double s = sim::SimConfig{}.segmenter.strength;  // the simulator's default
  const double m0 = pooledMiou(0.0), m05 = pooledMiou(0.5 * s), m1 = pooledMiou(s),
               m15 = pooledMiou(1.5 * s);
  std::printf(
      "rendered frames, pooled pixel mIoU: strength 0 %.1f, %.2f %.1f, %.2f %.1f, %.2f %.1f\n", m0,
      0.5 * s, m05, s, m1, 1.5 * s, m15);
  EXPECT_GT(m0, 97.0);  // only moving-* -> static mapping and nothing else
  EXPECT_GE(m1, kBandLow);
  EXPECT_LE(m1, kBandHigh);
  EXPECT_GT(m05, m1 + 5);
  EXPECT_LT(m15, m1 - 5);
}
