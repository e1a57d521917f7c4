# Driver tests: byte-level against the reference vectors, and each client against the
# simulated cell's servers over real sockets and pseudo-terminals (issue 6).
# `ctest -L drivers` runs them alone.
set_property(DIRECTORY PROPERTY LABELS drivers)
add_subdirectory(ur)
add_subdirectory(robotiq)
add_subdirectory(camera)
add_subdirectory(script)
add_subdirectory(program)
add_subdirectory(arm)
add_subdirectory(cell)
add_subdirectory(physics)
