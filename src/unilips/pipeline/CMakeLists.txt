unilips_module(pipeline
  SOURCES lidar_branch.cpp metrics.cpp run.cpp
  DEPS unilips::odometry unilips::dynamics unilips::io unilips::eval unilips::core
  PRIVATE_DEPS fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json)
