add_subdirectory(cli)
add_subdirectory(cpp)
add_subdirectory(cell-controller)

# The Python client (clients/python) and the curl examples (clients/curl) have no build step,
# only their tests against the server.
if(PUSHMOG_BUILD_TESTS AND TARGET pushmog-server)
  add_subdirectory(python)
  add_subdirectory(curl)
endif()
