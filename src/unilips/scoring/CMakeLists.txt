unilips_module(scoring
  SOURCES placeholder.cpp
  DEPS unilips::eval unilips::io unilips::core)
