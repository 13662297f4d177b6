unilips_test(test_scoring
  SOURCES test_placeholder.cpp
  DEPS unilips::scoring)
