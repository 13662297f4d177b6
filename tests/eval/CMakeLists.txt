unilips_test(test_eval
  SOURCES test_semantic.cpp test_semantic_reductions.cpp test_odometry.cpp test_mos.cpp
          test_dynamic_map.cpp test_detection.cpp test_depth.cpp
  DEPS unilips::eval unilips::io yaml-cpp)
