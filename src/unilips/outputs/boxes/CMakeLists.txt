# boxes module (§3.4): moving points -> HDBSCAN clusters -> cuboids -> Kalman tracks -> spline-
# smoothed boxes. Namespace unilips::boxes.
unilips_module(boxes
  SOURCES hdbscan.cpp cuboid.cpp detect.cpp tracker.cpp hungarian.cpp track_smoothing.cpp
  DEPS unilips::core
  PRIVATE_DEPS TBB::tbb Ceres::ceres)
