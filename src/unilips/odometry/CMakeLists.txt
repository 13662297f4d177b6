unilips_module(odometry
  SOURCES deskew.cpp odometry.cpp registration.cpp
  DEPS unilips::core
  PRIVATE_DEPS TBB::tbb)
