add_subdirectory(cli)
add_subdirectory(cpp)
add_subdirectory(cell-controller)

# The Python client (clients/python) has no build step, only its tests against the server.
if(PUSHMOG_BUILD_TESTS AND TARGET pushmog-server)
  add_subdirectory(python)
endif()
