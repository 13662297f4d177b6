unilips_module(pipeline
  SOURCES lidar_branch.cpp mapping_stage.cpp metrics.cpp run.cpp
  DEPS unilips::mapping unilips::odometry unilips::dynamics unilips::io unilips::eval unilips::core
  PRIVATE_DEPS fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json)
