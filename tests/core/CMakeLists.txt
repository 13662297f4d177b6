unilips_test(test_core
  SOURCES test_se3.cpp test_labels.cpp test_kdtree.cpp test_map_index.cpp test_scan_flags.cpp test_voxel_hash_map.cpp test_camera.cpp
  DEPS unilips::core)
