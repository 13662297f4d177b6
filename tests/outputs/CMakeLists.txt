unilips_test(test_outputs
  SOURCES test_moving_objects.cpp test_scan_semantics.cpp
  DEPS unilips::outputs)
