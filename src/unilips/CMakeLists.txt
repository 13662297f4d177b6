# Dependencies point one way: core <- eval, io <- sim, odometry, dynamics, mapping, image, fseg,
# fusion <- outputs <- pipeline <- apps; io, eval <- scoring (folders of predictions scored
# against a log's truth); io, core <- report (pictures of a finished run). fseg is the only library that links LibTorch (and its
# headers never include LibTorch's); the pipeline reaches it only through fseg_plugin, a shared
# module loaded when the ensemble is used.
add_subdirectory(core)
add_subdirectory(eval)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(odometry)
add_subdirectory(dynamics)
add_subdirectory(pipeline)
add_subdirectory(mapping)
add_subdirectory(image)
add_subdirectory(fseg)
add_subdirectory(fseg_plugin)
add_subdirectory(fusion)
add_subdirectory(outputs)
add_subdirectory(outputs/boxes)
add_subdirectory(outputs/densify)
add_subdirectory(scoring)
add_subdirectory(report)
