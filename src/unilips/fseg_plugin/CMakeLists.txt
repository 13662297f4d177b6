# fseg_plugin: the f_seg ensemble as the pipeline's label source, in a shared module that
# pipeline::loadEnsembleSource loads (dlopen) only when labels2d.source is ensemble. LibTorch
# and the ~290 libraries it needs then stay out of every other process: loading them costs
# about 1 s and 160 MB resident at each start.
add_library(unilips_fseg_plugin MODULE ensemble_source.cpp)
target_link_libraries(unilips_fseg_plugin PRIVATE unilips::fseg unilips::io unilips::core)
# The module carries its own copies of the static libraries it uses (hidden: one exported
# symbol), so they are compiled as position-independent code; without semantic interposition
# their code is as fast in the executables as before.
set_target_properties(unilips_fseg unilips_io unilips_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(lib unilips_fseg unilips_io unilips_core unilips_fseg_plugin)
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()
set_target_properties(unilips_fseg_plugin PROPERTIES CXX_VISIBILITY_PRESET hidden
                                                     VISIBILITY_INLINES_HIDDEN ON)
target_link_options(unilips_fseg_plugin PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
unilips_warnings(unilips_fseg_plugin)
