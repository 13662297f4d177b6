unilips_module(report
  SOURCES placeholder.cpp
  DEPS unilips::io unilips::core opencv::core
  PRIVATE_DEPS opencv::imgproc opencv::imgcodecs)
