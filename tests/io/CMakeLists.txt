unilips_test(test_io
  SOURCES test_bad_input.cpp test_calib.cpp test_kitti_odometry.cpp test_kitti_raw.cpp
          test_direct_file.cpp test_oxts.cpp test_timestamps.cpp test_writers.cpp test_boxes_file.cpp test_png_codec.cpp
  DEPS unilips::io opencv::imgcodecs PNG::PNG)
