# `unilips eval` (unilips::scoring) on hand-made logs and predictions, a 3-frame simulated drive
# and the real SemanticKITTI frames; test_cli.cpp runs the unilips program itself.
unilips_test(test_scoring
  SOURCES fixtures.cpp test_hand_log.cpp test_errors.cpp test_semantickitti.cpp
          test_simulated.cpp test_cli.cpp
  DEPS unilips::scoring unilips::sim unilips::io opencv::imgcodecs fmt::fmt
       nlohmann_json::nlohmann_json)
target_compile_definitions(test_scoring PRIVATE UNILIPS_CLI="$<TARGET_FILE:unilips>")
add_dependencies(test_scoring unilips)
