# io module: readers and writers of logs and of the output folder (KITTI raw / odometry /
# SemanticKITTI, PLY, PNG); every writer is atomic, every reader throws io::InputError.
unilips_module(io
  SOURCES atomic_file.cpp direct_file.cpp error.cpp image_png.cpp kitti_bin.cpp kitti_calib.cpp kitti_odometry.cpp
          kitti_raw.cpp label_file.cpp label_table_file.cpp oxts.cpp ply.cpp poses_file.cpp sequence.cpp text.cpp
          timestamps.cpp boxes_file.cpp png_encode.cpp png_decode.cpp png_inflate.cpp sweep_times.cpp
  DEPS unilips::core opencv::core
  PRIVATE_DEPS fmt::fmt spdlog::spdlog yaml-cpp nlohmann_json::nlohmann_json libdeflate::libdeflate PNG::PNG)
# No result changes; lets sweepPointTimes's loop vectorise (see the file).
set_source_files_properties(sweep_times.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-trapping-math")
