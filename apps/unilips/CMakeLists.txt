# The CLI: thin; CLI11 stays in main.cpp only (heavy to compile).
add_executable(unilips main.cpp commands.cpp config_yaml.cpp eval_command.cpp)
target_link_libraries(unilips PRIVATE unilips::pipeline unilips::scoring unilips::report unilips::sim unilips::io unilips::core CLI11::CLI11 fmt::fmt yaml-cpp
                      nlohmann_json::nlohmann_json)
unilips_warnings(unilips)
