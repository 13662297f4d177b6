unilips_test(test_boxes
  SOURCES test_hdbscan.cpp test_cuboid.cpp test_detect.cpp test_tracker.cpp test_hungarian.cpp
          test_track_smoothing.cpp
  DEPS unilips::boxes)
