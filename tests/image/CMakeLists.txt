unilips_test(test_image
  SOURCES test_label_image.cpp test_lifting.cpp
  DEPS unilips::image unilips::io)
