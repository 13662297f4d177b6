unilips_test(test_odometry
  SOURCES test_deskew.cpp test_lidar_branch.cpp test_odometry_kitti.cpp test_odometry_sim.cpp
  DEPS unilips::pipeline unilips::odometry unilips::io unilips::sim unilips::eval)
