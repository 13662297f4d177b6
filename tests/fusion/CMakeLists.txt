unilips_test(test_fusion
  SOURCES test_scan_matches.cpp test_accumulation.cpp test_propagation.cpp test_iwu.cpp
          test_iwu_scene.cpp test_ray_image.cpp test_short_lived.cpp
  DEPS unilips::fusion)
