unilips_test(test_pipeline
  SOURCES test_image_stage.cpp test_run.cpp
  DEPS unilips::pipeline unilips::sim unilips::io opencv::imgcodecs)
