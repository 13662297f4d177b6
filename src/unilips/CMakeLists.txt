# Dependencies point one way: core <- eval, io <- sim, odometry, dynamics, mapping <- pipeline
# <- apps.
add_subdirectory(core)
add_subdirectory(eval)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(odometry)
add_subdirectory(dynamics)
add_subdirectory(pipeline)
add_subdirectory(mapping)
