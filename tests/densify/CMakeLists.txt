unilips_test(test_densify
  SOURCES test_occlusion_culling.cpp test_dense_frame.cpp test_depth_map.cpp test_hidden_blocks.cpp
          test_seen_through.cpp test_spherical_bins.cpp test_sensor_lanes.cpp
          test_block_bins.cpp
  DEPS unilips::densify)
