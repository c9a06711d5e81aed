# One library per concern. Algorithms (kinematics, control, calibration, learning) are
# free of DDS; only cell_dds and the services touch the middleware.
add_subdirectory(core)
add_subdirectory(kinematics)
add_subdirectory(control)
add_subdirectory(sensing)
add_subdirectory(motion)
add_subdirectory(sim)
add_subdirectory(dds)
add_subdirectory(drivers)
add_subdirectory(calibration)
add_subdirectory(learning)
add_subdirectory(evaluation)
add_subdirectory(introspection)
