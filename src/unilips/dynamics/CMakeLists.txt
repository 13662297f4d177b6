unilips_module(dynamics
  SOURCES cluster.cpp mos.cpp range_image.cpp range_image_lanes.cpp
  DEPS unilips::core
  PRIVATE_DEPS TBB::tbb)
# No result changes; lets RangeImage::atMany's loop vectorise (see the file).
set_source_files_properties(range_image_lanes.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-trapping-math")
