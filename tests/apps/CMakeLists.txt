# The command-line program itself, run as a user would (fork / exec, signals).
unilips_test(test_cli
  SOURCES test_cli_resume.cpp
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE UNILIPS_CLI="$<TARGET_FILE:unilips>")
add_dependencies(test_cli unilips)
