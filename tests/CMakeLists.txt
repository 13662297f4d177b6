find_package(GTest REQUIRED)
include(GoogleTest)
# unilips_test(NAME SOURCES ... DEPS ...): one GoogleTest binary per module.
# Tests read the real recordings from ../shared/data (UNILIPS_DATA_DIR).
set(UNILIPS_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real test recordings")
function(unilips_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE UNILIPS_DATA_DIR="${UNILIPS_DATA_DIR}")
  unilips_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(eval)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(odometry)
