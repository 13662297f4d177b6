# scoring module: `unilips eval`, the file-reading layer over unilips::eval (prediction folders
# in the standard formats against a log's ground truth).
unilips_module(scoring
  SOURCES evaluate.cpp frames.cpp points.cpp boxes.cpp depth.cpp
  DEPS unilips::eval unilips::io unilips::core
  PRIVATE_DEPS unilips::odometry fmt::fmt nlohmann_json::nlohmann_json)
