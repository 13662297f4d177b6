unilips_module(mapping
  SOURCES keyframe.cpp loop_closure.cpp mapping.cpp pose_graph.cpp static_map.cpp
  DEPS unilips::core unilips::odometry
  PRIVATE_DEPS Ceres::ceres)
