unilips_module(sim
  SOURCES actors.cpp camera_render.cpp ground_truth.cpp imu.cpp kitti_writer.cpp lidar.cpp
          mesh.cpp path.cpp raycaster.cpp segmenter.cpp simulator.cpp street_furniture.cpp
          traffic.cpp world_highway.cpp world_urban.cpp
  DEPS unilips::core unilips::io opencv::core
  PRIVATE_DEPS embree TBB::tbb fmt::fmt opencv::imgproc)
