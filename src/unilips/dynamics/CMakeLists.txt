unilips_module(dynamics
  SOURCES cluster.cpp mos.cpp range_image.cpp
  DEPS unilips::core
  PRIVATE_DEPS TBB::tbb)
