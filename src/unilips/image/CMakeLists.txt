# image module: 2D label maps in any label space mapped to SemanticKITTI ids, and the
# occlusion-aware lifting of 2D labels onto LiDAR points (§3.2). No file access, no LibTorch.
unilips_module(image
  SOURCES label_image.cpp lifting.cpp
  DEPS unilips::core opencv::core
  PRIVATE_DEPS opencv::imgproc)
