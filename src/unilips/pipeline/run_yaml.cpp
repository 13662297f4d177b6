#include "unilips/pipeline/run_yaml.hpp"

#include <fmt/format.h>

namespace unilips::pipeline {
namespace {

// The fusion:, iwu: and fseg: sections.
std::string fusionYaml(const RunConfig& c) {
  const auto& f = c.fusion;
  const auto& w = f.iwu;
  const auto& e = c.image.labels.ensemble_files;
  const auto& ec = c.image.labels.ensemble;
  std::string closed_set;
  for (const auto& cs : e.closed_set)
    closed_set += fmt::format("\n    - {{model: \"{}\", label_table: \"{}\"}}", cs.model.string(),
                              cs.label_table.string());
  return fmt::format(
      "fusion:\n  accumulate: {}\n  propagate: {}\n  accumulation_radius_m: {}\n"
      "  propagation_radius_m: {}\n  semantics_correspondence_m: {}\n"
      "  moving_no_correspondence_m: {}\n  moving_neighbour_radius_m: {}\n"
      "  moving_min_neighbours: {}\n  drop_movable_max_observations: {}\n"
      "  short_lived_max_observations: {}\n  short_lived_radius_m: {}\n"
      "  short_lived_max_span_s: {}\n  short_lived_edge_margin_s: {}\niwu:\n  alpha: {}\n  "
      "tau_s: {}\n  r_max_m: {}\n"
      "  correspondence_m: {}\n  initial_p: {}\n  c_unlabelled: {}\n"
      "  one_update_per_map_point_per_scan: {}\n  else_search_m: {}\n"
      "  free_space_evidence: {}\n  free_space_pixel_deg: {}\n  free_space_neighbourhood_px: {}\n"
      "  free_space_margin_m: {}\n  free_space_margin_per_m: {}\n  free_space_max_range_m: {}\n"
      "  free_space_test: {}\n  free_space_ray_rho_m: {}\n  free_space_ray_margin_m: {}\n"
      "fseg:\n  mask_generator: \"{}\"\n  closed_set:{}\n"
      "  captioner: \"{}\"\n  image_text_scorer: \"{}\"\n  text_embeddings: \"{}\"\n"
      "  pixel_scorer: \"{}\"\n  pixel_text_embeddings: \"{}\"\n  vocabulary: \"{}\"\n"
      "  top_k: {}\n  tight_crop_scale: {}\n  caption_crop_scale: {}\n  pixel_crop_scale: {}\n"
      "  min_crop_px: {}\n  mask_downsample: {}\n  min_mask_pixels: {}\n  num_threads: {}\n",
      f.accumulate, f.propagate, f.accumulation.max_correspondence_m, f.propagation.radius_m,
      f.semantics.correspondence_m, f.moving.no_correspondence_m, f.moving.neighbour_radius_m,
      f.moving.min_neighbours, f.drop_movable_max_observations, f.short_lived.max_observations,
      f.short_lived.radius_m, f.short_lived.max_span_s, f.short_lived.edge_margin_s, w.alpha,
      w.tau_s, w.r_max_m, w.correspondence_m, w.initial_p, w.c_unlabelled,
      w.one_update_per_map_point_per_scan, w.else_search_m, w.free_space_evidence,
      w.free_space.image.res_deg, w.free_space.image.neighbourhood_px, w.free_space.margin_m,
      w.free_space.margin_per_m, w.free_space.max_range_m,
      w.free_space.along_rays ? "rays" : "image", w.free_space.rays.rho_m,
      w.free_space.rays.margin_m, e.mask_generator.string(),
      closed_set.empty() ? std::string(" []") : closed_set, e.captioner.string(),
      e.image_text_scorer.string(), e.text_embeddings.string(), e.pixel_scorer.string(),
      e.pixel_text_embeddings.string(), e.vocabulary.string(), ec.top_k, ec.tight_crop_scale,
      ec.caption_crop_scale, ec.pixel_crop_scale, ec.min_crop_px, ec.mask_downsample,
      ec.min_mask_pixels, ec.num_threads);
}

// The boxes: and densify: sections.
std::string outputsYaml(const RunConfig& c) {
  const auto& b = c.boxes;
  const auto& d = c.densify;
  const auto& cu = d.frame.culling;
  const char* rules[] = {"none", "fixed", "adaptive", "zbuffer"};
  return fmt::format(
      "boxes:\n  enabled: {}\n  smooth: {}\n  capture_time: {}\n  window_scans: {}\n  voxel_m: {}\n"
      "  min_cluster_size: {}\n  min_samples: {}\n  max_edge_m: {}\n  drop_static_clusters: {}\n"
      "  far_range_m: {}\n  far_min_cluster_size: {}\n  far_min_samples: {}\n"
      "  gate_m: {}\n  min_hits: {}\n  max_misses: {}\n  knot_spacing_s: {}\n"
      "densify:\n  enabled: {}\n  write_scans: {}\n  tracked_objects: {}\n  object_voxel_m: {}\n"
      "  cull_per_camera: {}\n  depth_window_half_px: {}\n  depth_edge_half_px: {}\n"
      "  compensate_ego_motion: {}\n  max_range_m: {}\n  skip_hidden_blocks: {}\n"
      "  seen_through: {}\n  seen_through_azimuth_deg: {}\n  seen_through_elevation_deg: {}\n"
      "  seen_through_base_m: {}\n  seen_through_alpha: {}\n"
      "  culling_rule: {}\n  "
      "azimuth_bin_deg: {}\n"
      "  elevation_bin_deg: {}\n  alpha: {}\n  base_m: {}\n  fixed_threshold_m: {}\n",
      b.enabled, b.smooth, b.capture_time, b.detect.window_scans, b.detect.voxel_m,
      b.detect.hdbscan.min_cluster_size, b.detect.hdbscan.min_samples, b.detect.hdbscan.max_edge_m,
      b.detect.drop_static_clusters, b.detect.far_range_m, b.detect.far_min_cluster_size,
      b.detect.far_min_samples, b.tracker.gate_m, b.tracker.min_hits, b.tracker.max_misses,
      b.smoothing.knot_spacing_s, d.enabled, d.write_scans, d.tracked_objects, d.object_voxel_m,
      d.cull_per_camera, d.depth_window_half_px, d.depth_edge_half_px, d.compensate_ego_motion,
      d.frame.max_range_m, d.frame.skip_hidden_blocks, d.frame.seen_through.enabled,
      d.frame.seen_through.azimuth_bin_deg, d.frame.seen_through.elevation_bin_deg,
      d.frame.seen_through.base_m, d.frame.seen_through.alpha, rules[static_cast<int>(cu.rule)],
      cu.azimuth_bin_deg, cu.elevation_bin_deg, cu.alpha, cu.base_m, cu.fixed_threshold_m);
}

}  // namespace

std::string runYaml(const std::filesystem::path& input, const RunConfig& config) {
  const auto& o = config.lidar.odometry;
  const auto& m = config.lidar.mos;
  const auto& li = config.image.lifting;
  return fmt::format(
      "# unilips run: resolved configuration\nversion: 0.1.0\ninput: {}\n"
      "odometry:\n  max_range_m: {}\n  min_range_m: {}\n  voxel_m: {}\n"
      "  ground_as_plane: {}\n  use_imu: {}\nmos:\n  window: {}\n"
      "  free_space_margin_m: {}\n  min_conflicts: {}\n"
      "labels2d:\n  source: {}\n  folder: \"{}\"\n  table: \"{}\"\n"
      "lifting:\n  occlusion_mask: {}\n  visibility_rule: {}\n  visibility_margin_m: {}\n"
      "  neighbourhood_half_width_px: {}\n  neighbourhood_half_height_px: {}\n"
      "  visibility_margin_per_m: {}\n  min_depth_m: {}\n  compensate_ego_motion: {}\n{}",
      std::filesystem::absolute(input).string(), o.max_range_m, o.min_range_m, o.voxel_m,
      o.ground_as_plane, config.lidar.use_imu, m.window, m.free_space_margin_m, m.min_conflicts,
      config.image.labels.source, config.image.labels.folder.string(),
      config.image.labels.table.string(), li.occlusion_mask,
      li.rule == image::VisibilityRule::kPaper ? "paper" : "surrounded", li.visibility_margin_m,
      li.neighbourhood_half_width_px, li.neighbourhood_half_height_px, li.visibility_margin_per_m,
      li.min_depth_m, config.image.compensate_ego_motion, fusionYaml(config) + outputsYaml(config));
}

}  // namespace unilips::pipeline
