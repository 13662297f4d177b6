# unilips_module(NAME SOURCES ... DEPS ...): one folder = one namespace = one static library.
function(unilips_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(unilips_${name} STATIC ${ARG_SOURCES})
  add_library(unilips::${name} ALIAS unilips_${name})
  target_include_directories(unilips_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(unilips_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  unilips_warnings(unilips_${name})
  # No fused multiply-adds formed from separate ones: the SIMD copies of core/simd_clones.hpp
  # for CPUs with FMA (AVX-512) then round as the portable build does, which has no FMA to use.
  target_compile_options(unilips_${name} PRIVATE -ffp-contract=off)
endfunction()

function(unilips_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
endfunction()
