unilips_module(fusion
  SOURCES scan_matches.cpp accumulation.cpp propagation.cpp spherical_image.cpp
    ray_image.cpp iwu.cpp short_lived.cpp
  DEPS unilips::core
  PRIVATE_DEPS TBB::tbb)
