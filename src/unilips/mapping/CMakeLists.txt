unilips_module(mapping
  SOURCES free_space.cpp imu_preintegration.cpp inertial_factor.cpp keyframe.cpp loop_closure.cpp
    mapping.cpp pose_graph.cpp static_map.cpp
  DEPS unilips::core unilips::odometry unilips::dynamics
  PRIVATE_DEPS Ceres::ceres TBB::tbb)
