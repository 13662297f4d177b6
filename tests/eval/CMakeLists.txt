unilips_test(test_eval SOURCES test_semantic.cpp DEPS unilips::eval)
