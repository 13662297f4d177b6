unilips_test(test_dynamics
  SOURCES test_range_image.cpp test_mos.cpp
  DEPS unilips::dynamics unilips::sim unilips::eval TBB::tbb)
