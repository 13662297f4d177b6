unilips_test(test_sim
  SOURCES test_path.cpp test_lidar_truth.cpp test_camera_truth.cpp test_imu.cpp test_realism.cpp
          test_simulate_files.cpp test_segmenter.cpp
          test_segmenter_on_render.cpp test_scenes.cpp
  DEPS unilips::sim unilips::io unilips::eval opencv::imgproc)
