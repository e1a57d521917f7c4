# Driver tests: byte-level against the reference vectors, and each client against the
# simulated cell's servers over real sockets and pseudo-terminals (issue 6).
# `ctest -L drivers` runs them alone.
set_property(DIRECTORY PROPERTY LABELS drivers)
foreach(pushmog_driver IN ITEMS ur robotiq camera script program arm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${pushmog_driver}/CMakeLists.txt)
    add_subdirectory(${pushmog_driver})
  endif()
endforeach()
