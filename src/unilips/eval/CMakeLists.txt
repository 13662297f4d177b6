unilips_module(eval
  SOURCES semantic.cpp semantic_reductions.cpp odometry.cpp mos.cpp dynamic_map.cpp detection.cpp
          depth.cpp range_counts.cpp
  DEPS unilips::core opencv::core)
# No result changes; lets the density metric's range loop vectorise (see the file).
set_source_files_properties(range_counts.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-trapping-math")
