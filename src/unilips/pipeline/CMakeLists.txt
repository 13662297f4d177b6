unilips_module(pipeline
  SOURCES boxes_stage.cpp densify_stage.cpp object_clouds.cpp fusion_stage.cpp image_stage.cpp fseg_plugin.cpp label_source.cpp lidar_branch.cpp mapping_stage.cpp metrics.cpp run.cpp run_outputs.cpp run_yaml.cpp frame_file.cpp stage_state.cpp heap_pages.cpp
  DEPS unilips::densify unilips::boxes unilips::outputs unilips::fusion unilips::image unilips::mapping unilips::odometry unilips::dynamics unilips::io unilips::eval unilips::core
  PRIVATE_DEPS TBB::tbb fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# The f_seg plugin (fseg_plugin/): built with the pipeline, found by its build path when it is
# not beside the executable (fseg_plugin.cpp).
add_dependencies(unilips_pipeline unilips_fseg_plugin)
set_source_files_properties(fseg_plugin.cpp PROPERTIES COMPILE_DEFINITIONS
                            UNILIPS_FSEG_PLUGIN_PATH="$<TARGET_FILE:unilips_fseg_plugin>")
