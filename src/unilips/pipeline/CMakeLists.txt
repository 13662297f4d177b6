unilips_module(pipeline
  SOURCES image_stage.cpp label_source.cpp lidar_branch.cpp mapping_stage.cpp metrics.cpp run.cpp
  DEPS unilips::image unilips::fseg unilips::mapping unilips::odometry unilips::dynamics unilips::io unilips::eval unilips::core
  PRIVATE_DEPS opencv::imgcodecs fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json)
