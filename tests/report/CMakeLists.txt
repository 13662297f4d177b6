unilips_test(test_report
  SOURCES test_placeholder.cpp
  DEPS unilips::report)
