unilips_module(pipeline
  SOURCES boxes_stage.cpp densify_stage.cpp fusion_stage.cpp image_stage.cpp label_source.cpp lidar_branch.cpp mapping_stage.cpp metrics.cpp run.cpp run_outputs.cpp run_yaml.cpp frame_file.cpp stage_state.cpp
  DEPS unilips::densify unilips::boxes unilips::outputs unilips::fusion unilips::image unilips::fseg unilips::mapping unilips::odometry unilips::dynamics unilips::io unilips::eval unilips::core
  PRIVATE_DEPS TBB::tbb opencv::imgcodecs fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json)
