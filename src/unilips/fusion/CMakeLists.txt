unilips_module(fusion
  SOURCES map_index.cpp accumulation.cpp propagation.cpp spherical_image.cpp ray_image.cpp iwu.cpp
  DEPS unilips::core
  PRIVATE_DEPS TBB::tbb)
