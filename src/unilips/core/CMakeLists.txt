unilips_module(core
  SOURCES camera.cpp kdtree.cpp label_table.cpp labels.cpp map_index.cpp map_index_queries.cpp se3.cpp
          voxel_hash_map.cpp
  DEPS Eigen3::Eigen
  PRIVATE_DEPS nanoflann::nanoflann TBB::tbb)
