unilips_test(test_mapping
  SOURCES test_pose_graph.cpp test_static_map.cpp test_mapping_sim.cpp test_free_space.cpp
    test_imu_preintegration.cpp test_mapping_imu.cpp test_voxel_cells.cpp
  DEPS unilips::mapping unilips::odometry unilips::pipeline unilips::sim unilips::io unilips::eval)
