unilips_module(eval SOURCES semantic.cpp DEPS unilips::core opencv::core)
