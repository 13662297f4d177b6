unilips_test(test_pipeline
  SOURCES test_fusion_stage.cpp test_image_stage.cpp test_run.cpp test_resume.cpp test_output_stages.cpp test_frame_file.cpp test_heap_pages.cpp test_object_clouds.cpp
  DEPS unilips::pipeline unilips::sim unilips::io opencv::imgcodecs)
