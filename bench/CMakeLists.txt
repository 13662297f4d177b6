find_package(benchmark REQUIRED)
# Every bench/bench_*.cpp becomes one Google Benchmark program linked to all modules.
file(GLOB UNILIPS_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${UNILIPS_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE unilips::pipeline unilips::odometry unilips::sim unilips::io unilips::eval unilips::fusion
                        unilips::core
                        benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE UNILIPS_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  unilips_warnings(${name})
endforeach()
