#include "config_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>

#include "unilips/io/error.hpp"

namespace unilips::app {
namespace {

using Setter = std::function<void(const YAML::Node&)>;

YAML::Node loadYaml(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw io::InputError(file, "no such file");
  try {
    return YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw io::InputError(file, std::string("malformed YAML: ") + e.what());
  }
}

// Applies the keys of section `name` (absent: nothing); unknown keys and bad values throw.
void applySection(const std::filesystem::path& file, const YAML::Node& root,
                  const std::string& name, const std::map<std::string, Setter>& keys) {
  const YAML::Node node = root[name];
  if (!node) return;
  if (!node.IsMap()) throw io::InputError(file, "'" + name + "' must be a map");
  for (const auto& kv : node) {
    const auto key = kv.first.as<std::string>();
    const auto it = keys.find(key);
    if (it == keys.end()) throw io::InputError(file, "unknown key " + name + "." + key);
    try {
      it->second(kv.second);
    } catch (const YAML::Exception& e) {
      throw io::InputError(file, name + "." + key + ": wrong type (" + e.what() + ")");
    } catch (const std::invalid_argument& e) {
      throw io::InputError(file, name + "." + key + ": " + e.what());
    }
  }
}

// The boxes: and densify: sections.
void applyOutputSections(const std::filesystem::path& file, const YAML::Node& root,
                         pipeline::RunConfig& c) {
  auto& b = c.boxes;
  applySection(
      file, root, "boxes",
      {{"enabled", [&](const YAML::Node& n) { b.enabled = n.as<bool>(); }},
       {"smooth", [&](const YAML::Node& n) { b.smooth = n.as<bool>(); }},
       {"capture_time", [&](const YAML::Node& n) { b.capture_time = n.as<bool>(); }},
       {"window_scans", [&](const YAML::Node& n) { b.detect.window_scans = n.as<int>(); }},
       {"voxel_m", [&](const YAML::Node& n) { b.detect.voxel_m = n.as<double>(); }},
       {"min_cluster_size",
        [&](const YAML::Node& n) { b.detect.hdbscan.min_cluster_size = n.as<int>(); }},
       {"min_samples", [&](const YAML::Node& n) { b.detect.hdbscan.min_samples = n.as<int>(); }},
       {"max_edge_m", [&](const YAML::Node& n) { b.detect.hdbscan.max_edge_m = n.as<double>(); }},
       {"drop_static_clusters",
        [&](const YAML::Node& n) { b.detect.drop_static_clusters = n.as<bool>(); }},
       {"far_range_m", [&](const YAML::Node& n) { b.detect.far_range_m = n.as<double>(); }},
       {"far_min_cluster_size",
        [&](const YAML::Node& n) { b.detect.far_min_cluster_size = n.as<int>(); }},
       {"far_min_samples", [&](const YAML::Node& n) { b.detect.far_min_samples = n.as<int>(); }},
       {"gate_m", [&](const YAML::Node& n) { b.tracker.gate_m = n.as<double>(); }},
       {"min_hits", [&](const YAML::Node& n) { b.tracker.min_hits = n.as<int>(); }},
       {"max_misses", [&](const YAML::Node& n) { b.tracker.max_misses = n.as<int>(); }},
       {"knot_spacing_s",
        [&](const YAML::Node& n) { b.smoothing.knot_spacing_s = n.as<double>(); }}});
  if (b.detect.window_scans < 1 || b.detect.window_scans % 2 == 0 || !(b.detect.voxel_m > 0) ||
      b.detect.hdbscan.min_cluster_size < 2 || b.detect.hdbscan.min_samples < 1 ||
      b.detect.far_range_m < 0 || b.detect.far_min_cluster_size < 2 ||
      b.detect.far_min_samples < 1 || !(b.detect.hdbscan.max_edge_m > 0) ||
      !(b.tracker.gate_m > 0) || b.tracker.min_hits < 1 || b.tracker.max_misses < 0 ||
      !(b.smoothing.knot_spacing_s > 0))
    throw io::InputError(file,
                         "boxes: window_scans must be odd >= 1, min_cluster_size >= 2, "
                         "min_samples and min_hits >= 1, max_misses >= 0, distances > 0");
  auto& d = c.densify;
  auto& cu = d.frame.culling;
  auto& st = d.frame.seen_through;
  applySection(
      file, root, "densify",
      {{"enabled", [&](const YAML::Node& n) { d.enabled = n.as<bool>(); }},
       {"write_scans", [&](const YAML::Node& n) { d.write_scans = n.as<bool>(); }},
       {"tracked_objects", [&](const YAML::Node& n) { d.tracked_objects = n.as<bool>(); }},
       {"object_voxel_m", [&](const YAML::Node& n) { d.object_voxel_m = n.as<double>(); }},
       {"cull_per_camera", [&](const YAML::Node& n) { d.cull_per_camera = n.as<bool>(); }},
       {"depth_window_half_px", [&](const YAML::Node& n) { d.depth_window_half_px = n.as<int>(); }},
       {"depth_edge_half_px", [&](const YAML::Node& n) { d.depth_edge_half_px = n.as<int>(); }},
       {"compensate_ego_motion",
        [&](const YAML::Node& n) { d.compensate_ego_motion = n.as<bool>(); }},
       {"seen_through", [&](const YAML::Node& n) { st.enabled = n.as<bool>(); }},
       {"seen_through_azimuth_deg",
        [&](const YAML::Node& n) { st.azimuth_bin_deg = n.as<double>(); }},
       {"seen_through_elevation_deg",
        [&](const YAML::Node& n) { st.elevation_bin_deg = n.as<double>(); }},
       {"seen_through_base_m", [&](const YAML::Node& n) { st.base_m = n.as<double>(); }},
       {"seen_through_alpha", [&](const YAML::Node& n) { st.alpha = n.as<double>(); }},
       {"max_range_m", [&](const YAML::Node& n) { d.frame.max_range_m = n.as<double>(); }},
       {"skip_hidden_blocks",
        [&](const YAML::Node& n) { d.frame.skip_hidden_blocks = n.as<bool>(); }},
       {"culling_rule",
        [&](const YAML::Node& n) {
          const auto v = n.as<std::string>();
          const std::map<std::string, densify::CullingRule> rules = {
              {"none", densify::CullingRule::none},
              {"fixed", densify::CullingRule::fixed},
              {"adaptive", densify::CullingRule::adaptive},
              {"zbuffer", densify::CullingRule::zbuffer}};
          if (!rules.count(v))
            throw std::invalid_argument("'" + v + "' is not none, fixed, adaptive or zbuffer");
          cu.rule = rules.at(v);
        }},
       {"azimuth_bin_deg", [&](const YAML::Node& n) { cu.azimuth_bin_deg = n.as<double>(); }},
       {"elevation_bin_deg", [&](const YAML::Node& n) { cu.elevation_bin_deg = n.as<double>(); }},
       {"alpha", [&](const YAML::Node& n) { cu.alpha = n.as<double>(); }},
       {"base_m", [&](const YAML::Node& n) { cu.base_m = n.as<double>(); }},
       {"fixed_threshold_m", [&](const YAML::Node& n) { cu.fixed_threshold_m = n.as<double>(); }}});
  const auto bad_bin = [](double deg) { return !(deg > 0 && deg <= 360); };
  if (!(d.frame.max_range_m > 0) || d.depth_window_half_px < 0 || d.depth_edge_half_px < 0 ||
      bad_bin(cu.azimuth_bin_deg) || bad_bin(cu.elevation_bin_deg) || cu.alpha < 0 ||
      cu.base_m < 0 || cu.fixed_threshold_m < 0 || bad_bin(st.azimuth_bin_deg) ||
      bad_bin(st.elevation_bin_deg) || !(st.base_m >= 0) || !(st.alpha >= 0) ||
      !(d.object_voxel_m >= 0 && d.object_voxel_m <= 10))
    throw io::InputError(file,
                         "densify: range > 0, bins in (0, 360] deg, windows and thresholds >= 0, "
                         "object_voxel_m in [0, 10] m");
}

}  // namespace

void loadRunConfig(const std::filesystem::path& file, pipeline::RunConfig& c) {
  const YAML::Node root = loadYaml(file);
  const std::filesystem::path base = std::filesystem::absolute(file).parent_path();
  const auto path = [&](const YAML::Node& n) {
    const std::filesystem::path p = n.as<std::string>();
    return p.empty() || p.is_absolute() ? p : base / p;
  };
  auto& l = c.image.labels;
  applySection(file, root, "labels2d",
               {{"source",
                 [&](const YAML::Node& n) {
                   l.source = n.as<std::string>();
                   if (l.source != "auto" && l.source != "folder" && l.source != "ensemble" &&
                       l.source != "simulator" && l.source != "none")
                     throw std::invalid_argument(
                         "'" + l.source + "' is not auto, folder, ensemble, simulator or none");
                 }},
                {"folder", [&](const YAML::Node& n) { l.folder = path(n); }},
                {"table", [&](const YAML::Node& n) { l.table = path(n); }}});
  auto& ef = l.ensemble_files;
  auto& ec = l.ensemble;
  applySection(
      file, root, "fseg",
      {{"mask_generator", [&](const YAML::Node& n) { ef.mask_generator = path(n); }},
       {"closed_set",
        [&](const YAML::Node& n) {
          if (!n.IsSequence())
            throw std::invalid_argument("must be a list of {model, label_table}");
          ef.closed_set.clear();
          for (const auto& e : n) {
            if (!e.IsMap() || !e["model"] || !e["label_table"])
              throw std::invalid_argument("each entry needs model and label_table");
            ef.closed_set.push_back({path(e["model"]), path(e["label_table"])});
          }
        }},
       {"captioner", [&](const YAML::Node& n) { ef.captioner = path(n); }},
       {"image_text_scorer", [&](const YAML::Node& n) { ef.image_text_scorer = path(n); }},
       {"text_embeddings", [&](const YAML::Node& n) { ef.text_embeddings = path(n); }},
       {"pixel_scorer", [&](const YAML::Node& n) { ef.pixel_scorer = path(n); }},
       {"pixel_text_embeddings", [&](const YAML::Node& n) { ef.pixel_text_embeddings = path(n); }},
       {"vocabulary", [&](const YAML::Node& n) { ef.vocabulary = path(n); }},
       {"top_k", [&](const YAML::Node& n) { ec.top_k = n.as<int>(); }},
       {"tight_crop_scale", [&](const YAML::Node& n) { ec.tight_crop_scale = n.as<double>(); }},
       {"caption_crop_scale", [&](const YAML::Node& n) { ec.caption_crop_scale = n.as<double>(); }},
       {"pixel_crop_scale", [&](const YAML::Node& n) { ec.pixel_crop_scale = n.as<double>(); }},
       {"min_crop_px", [&](const YAML::Node& n) { ec.min_crop_px = n.as<int>(); }},
       {"mask_downsample", [&](const YAML::Node& n) { ec.mask_downsample = n.as<int>(); }},
       {"min_mask_pixels", [&](const YAML::Node& n) { ec.min_mask_pixels = n.as<int>(); }},
       {"num_threads", [&](const YAML::Node& n) { ec.num_threads = n.as<int>(); }}});
  auto& fu = c.fusion;
  applySection(
      file, root, "fusion",
      {{"accumulate", [&](const YAML::Node& n) { fu.accumulate = n.as<bool>(); }},
       {"propagate", [&](const YAML::Node& n) { fu.propagate = n.as<bool>(); }},
       {"accumulation_radius_m",
        [&](const YAML::Node& n) { fu.accumulation.max_correspondence_m = n.as<double>(); }},
       {"propagation_radius_m",
        [&](const YAML::Node& n) { fu.propagation.radius_m = n.as<double>(); }},
       {"semantics_correspondence_m",
        [&](const YAML::Node& n) { fu.semantics.correspondence_m = n.as<double>(); }},
       {"moving_no_correspondence_m",
        [&](const YAML::Node& n) { fu.moving.no_correspondence_m = n.as<double>(); }},
       {"moving_neighbour_radius_m",
        [&](const YAML::Node& n) { fu.moving.neighbour_radius_m = n.as<double>(); }},
       {"moving_min_neighbours",
        [&](const YAML::Node& n) { fu.moving.min_neighbours = n.as<int>(); }},
       {"drop_movable_max_observations",
        [&](const YAML::Node& n) { fu.drop_movable_max_observations = n.as<std::size_t>(); }},
       {"short_lived_max_observations",
        [&](const YAML::Node& n) { fu.short_lived.max_observations = n.as<uint32_t>(); }},
       {"short_lived_radius_m",
        [&](const YAML::Node& n) { fu.short_lived.radius_m = n.as<double>(); }},
       {"short_lived_max_span_s",
        [&](const YAML::Node& n) { fu.short_lived.max_span_s = n.as<double>(); }},
       {"short_lived_edge_margin_s",
        [&](const YAML::Node& n) { fu.short_lived.edge_margin_s = n.as<double>(); }}});
  for (const double r :
       {fu.accumulation.max_correspondence_m, fu.propagation.radius_m,
        fu.semantics.correspondence_m, fu.moving.no_correspondence_m, fu.moving.neighbour_radius_m})
    if (!(r > 0)) throw io::InputError(file, "fusion: every radius must be > 0");
  if (fu.moving.min_neighbours < 0)
    throw io::InputError(file, "fusion.moving_min_neighbours must be >= 0");
  if (!(fu.short_lived.radius_m > 0))
    throw io::InputError(file, "fusion.short_lived_radius_m must be > 0");
  if (!(fu.short_lived.max_span_s >= 0) || !(fu.short_lived.edge_margin_s >= 0))
    throw io::InputError(
        file, "fusion.short_lived_max_span_s and short_lived_edge_margin_s must be >= 0");
  auto& iwu = c.fusion.iwu;
  applySection(
      file, root, "iwu",
      {{"alpha", [&](const YAML::Node& n) { iwu.alpha = n.as<double>(); }},
       {"tau_s", [&](const YAML::Node& n) { iwu.tau_s = n.as<double>(); }},
       {"r_max_m", [&](const YAML::Node& n) { iwu.r_max_m = n.as<double>(); }},
       {"correspondence_m", [&](const YAML::Node& n) { iwu.correspondence_m = n.as<double>(); }},
       {"initial_p", [&](const YAML::Node& n) { iwu.initial_p = n.as<double>(); }},
       {"c_unlabelled", [&](const YAML::Node& n) { iwu.c_unlabelled = n.as<double>(); }},
       {"one_update_per_map_point_per_scan",
        [&](const YAML::Node& n) { iwu.one_update_per_map_point_per_scan = n.as<bool>(); }},
       {"else_search_m", [&](const YAML::Node& n) { iwu.else_search_m = n.as<double>(); }},
       {"free_space_evidence",
        [&](const YAML::Node& n) { iwu.free_space_evidence = n.as<bool>(); }},
       {"free_space_pixel_deg",
        [&](const YAML::Node& n) { iwu.free_space.image.res_deg = n.as<float>(); }},
       {"free_space_neighbourhood_px",
        [&](const YAML::Node& n) { iwu.free_space.image.neighbourhood_px = n.as<int>(); }},
       {"free_space_margin_m",
        [&](const YAML::Node& n) { iwu.free_space.margin_m = n.as<float>(); }},
       {"free_space_margin_per_m",
        [&](const YAML::Node& n) { iwu.free_space.margin_per_m = n.as<float>(); }},
       {"free_space_max_range_m",
        [&](const YAML::Node& n) { iwu.free_space.max_range_m = n.as<float>(); }},
       {"free_space_test",
        [&](const YAML::Node& n) {
          const auto v = n.as<std::string>();
          if (v != "image" && v != "rays")
            throw std::invalid_argument("'" + v + "' is not image or rays");
          iwu.free_space.along_rays = v == "rays";
        }},
       {"free_space_ray_rho_m",
        [&](const YAML::Node& n) { iwu.free_space.rays.rho_m = n.as<float>(); }},
       {"free_space_ray_margin_m",
        [&](const YAML::Node& n) { iwu.free_space.rays.margin_m = n.as<float>(); }}});
  if (!(iwu.free_space.image.res_deg > 0) || iwu.free_space.image.neighbourhood_px < 0 ||
      iwu.free_space.margin_m < 0 || iwu.free_space.margin_per_m < 0 ||
      !(iwu.free_space.max_range_m > 0))
    throw io::InputError(file,
                         "iwu.free_space_*: pixel and range must be > 0, margins and "
                         "neighbourhood >= 0");
  auto& li = c.image.lifting;
  applySection(file, root, "lifting",
               {{"occlusion_mask", [&](const YAML::Node& n) { li.occlusion_mask = n.as<bool>(); }},
                {"visibility_rule",
                 [&](const YAML::Node& n) {
                   const auto v = n.as<std::string>();
                   if (v != "paper" && v != "surrounded")
                     throw std::invalid_argument("'" + v + "' is not paper or surrounded");
                   li.rule = v == "paper" ? image::VisibilityRule::kPaper
                                          : image::VisibilityRule::kSurrounded;
                 }},
                {"visibility_margin_m",
                 [&](const YAML::Node& n) { li.visibility_margin_m = n.as<double>(); }},
                {"visibility_margin_per_m",
                 [&](const YAML::Node& n) { li.visibility_margin_per_m = n.as<double>(); }},
                {"neighbourhood_half_width_px",
                 [&](const YAML::Node& n) { li.neighbourhood_half_width_px = n.as<int>(); }},
                {"neighbourhood_half_height_px",
                 [&](const YAML::Node& n) { li.neighbourhood_half_height_px = n.as<int>(); }},
                {"min_depth_m", [&](const YAML::Node& n) { li.min_depth_m = n.as<double>(); }},
                {"compensate_ego_motion",
                 [&](const YAML::Node& n) { c.image.compensate_ego_motion = n.as<bool>(); }}});
  if (li.neighbourhood_half_width_px < 0 || li.neighbourhood_half_height_px < 0)
    throw io::InputError(file, "lifting.neighbourhood_half_*_px must be >= 0");
  applyOutputSections(file, root, c);
}

void loadSimConfig(const std::filesystem::path& file, sim::SimConfig& c) {
  const YAML::Node root = loadYaml(file);
  const std::map<std::string, Setter> keys = {
      {"scene", [&](const YAML::Node& n) { c.world.scene = sim::parseScene(n.as<std::string>()); }},
      {"frames", [&](const YAML::Node& n) { c.frames = n.as<int>(); }},
      {"seed", [&](const YAML::Node& n) { c.world.seed = n.as<uint64_t>(); }},
      {"lidar", [&](const YAML::Node& n) { c.lidar = n.as<std::string>(); }},
      {"loop", [&](const YAML::Node& n) { c.world.loop = n.as<bool>(); }},
      {"ego_speed_m_s", [&](const YAML::Node& n) { c.world.ego_speed_m_s = n.as<double>(); }},
      {"ego_max_lateral_accel_m_s2",
       [&](const YAML::Node& n) { c.world.ego_max_lateral_accel_m_s2 = n.as<double>(); }},
      {"traffic_density", [&](const YAML::Node& n) { c.world.traffic_density = n.as<double>(); }},
      {"block_m", [&](const YAML::Node& n) { c.world.block_m = n.as<double>(); }},
      {"camera", [&](const YAML::Node& n) { c.camera = n.as<bool>(); }},
      {"camera_lag_s", [&](const YAML::Node& n) { c.camera_lag_s = n.as<double>(); }},
      {"calib_error_deg", [&](const YAML::Node& n) { c.calib_error_deg = n.as<double>(); }},
      {"calib_error_m", [&](const YAML::Node& n) { c.calib_error_m = n.as<double>(); }},
      {"segmenter_strength", [&](const YAML::Node& n) { c.segmenter.strength = n.as<double>(); }},
      {"imu",
       [&](const YAML::Node& n) {
         const std::map<std::string, double*> f = {{"rate_hz", &c.imu.rate_hz},
                                                   {"accel_noise_m_s2", &c.imu.accel_noise_m_s2},
                                                   {"gyro_noise_rad_s", &c.imu.gyro_noise_rad_s},
                                                   {"accel_bias_m_s2", &c.imu.accel_bias_m_s2},
                                                   {"gyro_bias_rad_s", &c.imu.gyro_bias_rad_s},
                                                   {"accel_bias_walk", &c.imu.accel_bias_walk},
                                                   {"gyro_bias_walk", &c.imu.gyro_bias_walk}};
         for (const auto& kv : n) {
           const auto key = kv.first.as<std::string>();
           if (!f.count(key)) throw io::InputError(file, "unknown key simulate.imu." + key);
           *f.at(key) = kv.second.as<double>();
         }
       }},
  };
  applySection(file, root, "simulate", keys);
  if (c.frames <= 0) throw io::InputError(file, "simulate.frames must be positive");
}

}  // namespace unilips::app
