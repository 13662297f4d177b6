unilips_test(test_fusion
  SOURCES test_map_index.cpp test_accumulation.cpp test_propagation.cpp
  DEPS unilips::fusion)
