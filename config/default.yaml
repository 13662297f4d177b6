# unilips defaults. Keys map 1:1 to the fields of the parameter structs in src/unilips/*/;
# units in the comments. `unilips simulate --config FILE` reads the `simulate:` section; any
# command-line option given as well wins.

simulate:
  scene: urban            # urban (KITTI-like street grid) | highway (long range, fast traffic)
  frames: 100             # LiDAR sweeps at 10 Hz
  seed: 1                 # same seed, byte-identical output
  lidar: hdl64            # hdl64 (64 beams, -24.9..+2 deg, 120 m) | longrange (128 beams, 250 m)
  loop: false             # urban: drive around one block back to the start
  ego_speed_m_s: 0        # 0 = scene default (urban 9 m/s, highway 25 m/s)
  ego_max_lateral_accel_m_s2: 3.0  # the ego slows for curves (0 = constant speed through them)
  traffic_density: 1.0    # scales the number of moving actors
  block_m: 80             # urban street-grid pitch, m
  camera: true            # render image_02 with its ground truth
  camera_lag_s: 0.01      # camera exposure after the LiDAR faces forward, s
  calib_error_deg: 0.15   # true camera rotation minus the written calibration, deg (our choice:
                          # enough to make labels bleed across borders as on real rigs)
  calib_error_m: 0.01     # ... translation, m
  segmenter_strength: 0.62 # simulated 2D segmenter errors; 0.62 gives ~60 % pixel mIoU on the
                          # rendered urban frames, near the paper's f_seg (0 = perfect)
  imu:
    rate_hz: 100
    accel_noise_m_s2: 0.03     # white noise per sample, 1 sigma
    gyro_noise_rad_s: 0.002
    accel_bias_m_s2: 0.02      # initial bias, 1 sigma per axis
    gyro_bias_rad_s: 0.0005
    accel_bias_walk: 0.002     # m/s^2 per sqrt(s)
    gyro_bias_walk: 0.0001     # rad/s per sqrt(s)

# `unilips run --config FILE` reads the sections below; relative paths are from this file's
# folder.
labels2d:                 # where the 2D label maps come from (§3.2)
  source: auto            # auto (the simulator's seg2d/ when present, else none) | folder |
                          # ensemble | simulator | none
  folder: ""              # folder source: <folder>/<camera>/<frame>.png, 8- or 16-bit class ids
  table: ""               # their label table (label_tables/*.yaml); empty = SemanticKITTI ids

fseg:                     # the f_seg ensemble (labels2d.source: ensemble); docs/fseg.md gives
                          # the tensor contract of each model and how to export them
  # mask_generator: models/sam2_masks.pt
  # closed_set:
  #   - {model: models/oneformer_coco.pt, label_table: label_tables/coco_panoptic.yaml}
  #   - {model: models/oneformer_ade20k.pt, label_table: label_tables/ade20k.yaml}
  #   - {model: models/oneformer_cityscapes.pt, label_table: label_tables/cityscapes.yaml}
  # captioner: models/blip_words.pt
  # image_text_scorer: models/clip_image.pt
  # text_embeddings: models/clip_text_embeddings.pt
  # pixel_scorer: models/clipseg.pt
  # pixel_text_embeddings: ""   # empty: text_embeddings
  vocabulary: fseg/vocabulary.yaml
  top_k: 3                # shortlist after the image-text re-ranking (paper: 3)
  tight_crop_scale: 1.0   # crops, x the mask's box: image-text scorer ...
  caption_crop_scale: 1.5 # ... captioner ...
  pixel_crop_scale: 2.0   # ... per-pixel scorer (ours: the paper names no user of the 2.0x crop)
  min_crop_px: 16         # smallest crop side, pixels
  mask_downsample: 2      # the mask generator sees the frame shrunk by this factor (ours)
  min_mask_pixels: 64     # smaller masks take the closed-set vote (ours)
  num_threads: 2          # LibTorch threads

lifting:                  # occlusion-aware lifting of the 2D labels onto the scans (§3.2)
  occlusion_mask: true
  visibility_rule: surrounded   # paper: d <= min(D(N(u,v))) + margin (the paper itself: margin
                          # per m 0, window 2 x 2) | surrounded (ours):
                          # hidden only by nearer points on opposite sides (see README)
  visibility_margin_m: 0.5      # the paper's 0.5 m
  visibility_margin_per_m: 0.05 # ours: + 5 % of the depth (0 = the paper's constant margin)
  neighbourhood_half_width_px: 1    # N(u,v) is (2w+1) x (2h+1) px; not given by the paper:
  neighbourhood_half_height_px: 4   # chosen on the simulated drive (BENCHMARK.md, "Lifting")
  min_depth_m: 0.5        # nearer points are not lifted
  compensate_ego_motion: true   # move each scan to the image's exposure time

fusion:                   # label accumulation, propagation and outputs (§3.3, §3.4)
  accumulate: true        # false (ablation): each scan keeps its own lifted labels
  propagate: true         # false (ablation): map labels are the accumulated arg-max only
  accumulation_radius_m: 0.2      # a labelled scan point counts on its nearest map point within
                                  # this (ours: a 0.1 m voxel's point is <= 0.17 m from the scan
                                  # points it holds)
  propagation_radius_m: 0.2       # Algorithm 1's r (paper); sigma = r / 2
  semantics_correspondence_m: 0.2 # a scan point reads its label off the map point within this
  moving_no_correspondence_m: 0.15  # ours: a moving candidate has no M_refined point this near
                                  # (0.30 m lets the road explain the vehicles' lowest 0.3 m)
  moving_neighbour_radius_m: 1.0  # ... and at least moving_min_neighbours other candidates
  moving_min_neighbours: 2        # within this radius (paper: 2 within 1 m)
  drop_movable_max_observations: 2  # ours: movable-labelled map points seen by at most this
                                    # many scans leave M_refined (0 = off; DA +1.4 on the drive)
  short_lived_max_observations: 1   # ours: an unlabelled map point seen by at most this many
                                    # scans leaves M_refined (0 = off; DA +1.8 on the drive) ...
  short_lived_radius_m: 0.5         # ... when every map point within this radius, m, ...
  short_lived_max_span_s: 1.0       # ... was matched only within this window, s (a mover's trail)
  short_lived_edge_margin_s: 1.0    # windows this near the log's first / last scan: not judged, s

iwu:                      # Iterative Weighted Update f_IWU (§3.3; src/unilips/fusion/iwu.hpp)
  alpha: 0.7              # paper
  tau_s: 0.5              # paper: static when P >= tau_s
  r_max_m: 200            # paper: full-credibility radius of r*
  correspondence_m: 0.30  # paper: in-branch radius
  initial_p: 0.5          # ours: tau_s, a map point stays unless the scans speak against it
  c_unlabelled: 0.5       # ours: C of a never-labelled map point (maximal ambiguity)
  one_update_per_map_point_per_scan: true  # ours: false = one update per scan point
  else_search_m: 1.0      # ours: the else-branch updates the nearest map point within this
  free_space_evidence: false  # ours: true adds P <- alpha P for map points a scan saw through
  # The free-space test (ours): a map point is seen through when the scan's min-filtered range
  # image returns beyond d + margin_m + margin_per_m * d along its direction. On the 100-frame
  # drive (BENCHMARK.md, "Fusion"): these defaults SA 99.87 / DA 92.31; 0.2 deg pixels and 5 % of
  # the range SA 98.48 / DA 93.59; without the 3x3 min filter grazing ground is "seen through"
  # (SA 65.8).
  free_space_pixel_deg: 0.4
  free_space_neighbourhood_px: 1
  free_space_margin_m: 0.3
  free_space_margin_per_m: 0.01
  free_space_max_range_m: 80
  # free_space_test: image = the min-filtered range image above; rays = along the scan's own
  # rays (src/unilips/fusion/ray_image.hpp): a ray passing within rho of the point and ending
  # beyond it by margin + rho / tan(grazing). Rays: SA 98.85 / DA 93.62 on the 100-frame drive.
  free_space_test: image
  free_space_ray_rho_m: 0.1
  free_space_ray_margin_m: 0.3

boxes:                    # 3D boxes and tracks of moving objects (§3.4; src/unilips/outputs/boxes)
  enabled: true
  smooth: true            # the paper's spline fit of x/y and cos/sin(yaw); false = tracker boxes
  capture_time: true      # ours: detections moved from the beam's time to the frame time first
  window_scans: 3         # paper: moving points of 3 consecutive scans, aligned with T'
  voxel_m: 0.3            # ours: downsampling before HDBSCAN
  min_cluster_size: 10    # HDBSCAN (ours)
  min_samples: 5          # HDBSCAN core distance: k-th neighbour, the point itself counted
  max_edge_m: 1.0         # ours: MST edges longer than this are not built (objects > 1 m apart)
  drop_static_clusters: true  # ours: clusters labelled mostly non-movable make no box
  far_range_m: 100        # ours: beyond this, clusters from a second pass with smaller clusters
  far_min_cluster_size: 5 # (a far object returns a few dozen points; 0 m = off)
  far_min_samples: 3
  gate_m: 2.0             # tracker association gate on bird's-eye centre distance (+0.1 s x speed)
  min_hits: 3             # a track is confirmed after this many matched frames
  max_misses: 5           # ... and ends after more unmatched frames than this
  knot_spacing_s: 0.5     # spline knots (ours; the paper gives none)

densify:                  # dense scans and depth maps (§3.4; src/unilips/outputs/densify)
  enabled: true
  write_scans: true       # dense/velodyne/<frame>.bin: ~12 MB per hdl64 frame
  tracked_objects: true   # re-introduce each tracked object's accumulated points at its box pose
  object_voxel_m: 0.03    # ours: ... one per 3 cm cube of the box frame (0 = every point)
  cull_per_camera: false  # ours: depth maps cull again about each camera centre (measured worse)
  depth_window_half_px: 2 # ours: and over a sliding 5x5 window in the image (0 = off)
  depth_edge_half_px: 2   # ours: clear pixels within 2 px of a much farther one (0 = off)
  compensate_ego_motion: true  # depth maps at the image's timestamp (ego motion since the scan)
  max_range_m: 250        # map points farther from the sensor are not used, m
  skip_hidden_blocks: true  # skip 2 m map blocks hidden whole behind nearer points (same output, faster)
  seen_through: true      # ours: drop map / object points the raw scan's beams passed through
  seen_through_azimuth_deg: 0.2    # its bins (unions of culling bins): about one hdl64 beam, deg
  seen_through_elevation_deg: 0.4
  seen_through_base_m: 1.0         # seen through: nearest return in the bin beyond r + base + alpha r
  seen_through_alpha: 0.05
  culling_rule: adaptive  # paper: r <= r_min + base_m + alpha r; also none | fixed | zbuffer
  azimuth_bin_deg: 0.2    # spherical bins (the paper gives none); 0.1 is better, slower
  elevation_bin_deg: 0.2
  alpha: 0.05             # T(r) = base_m + alpha r (the paper: "alpha small")
  base_m: 1.0             # the paper's 1 m
  fixed_threshold_m: 1.0  # culling_rule fixed: r <= r_min + this
