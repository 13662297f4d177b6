# densify module (§3.4): static map around each pose + moving objects -> adaptive spherical
# occlusion culling -> dense scans and depth maps. Namespace unilips::densify.
unilips_module(densify
  SOURCES occlusion_culling.cpp static_map_tiles.cpp hidden_blocks.cpp dense_frame.cpp depth_map.cpp
          seen_through.cpp spherical_bins.cpp sensor_lanes.cpp block_bins.cpp
  DEPS unilips::core opencv::core
  PRIVATE_DEPS TBB::tbb opencv::imgproc)
# No result changes; lets BinGrid::binsOf's loop vectorise (see the file).
set_source_files_properties(spherical_bins.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-trapping-math")
# No result changes; lets projectDepth's float pre-test vectorise (see the file).
set_source_files_properties(depth_map.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
# No result changes; lets detail::toSensor's loop vectorise (see the file).
set_source_files_properties(sensor_lanes.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-trapping-math")
