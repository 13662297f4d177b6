unilips_module(eval
  SOURCES semantic.cpp semantic_reductions.cpp odometry.cpp mos.cpp dynamic_map.cpp detection.cpp
          depth.cpp
  DEPS unilips::core opencv::core)
