# unilips_module(NAME SOURCES ... DEPS ...): one folder = one namespace = one static library.
function(unilips_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(unilips_${name} STATIC ${ARG_SOURCES})
  add_library(unilips::${name} ALIAS unilips_${name})
  target_include_directories(unilips_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(unilips_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  unilips_warnings(unilips_${name})
endfunction()

function(unilips_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
endfunction()
