# The Python client's tests (unittest, standard library only) against the real pushmog-server,
# the pushmog CLI's plans and loopback fakes. Debian's python3 is the 3.11 the package targets;
# bytecode goes to the build tree, not next to the sources.
add_test(NAME python_client
         COMMAND ${PUSHMOG_SYSTEM_PYTHON3} -m unittest discover --start-directory tests --verbose
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_client PROPERTIES
  LABELS "integration;client"
  TIMEOUT 600
  ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PYTHONPYCACHEPREFIX=${CMAKE_CURRENT_BINARY_DIR}/pycache;PUSHMOG_SERVER=$<TARGET_FILE:pushmog-server>;PUSHMOG_CLI=$<TARGET_FILE:pushmog>;PUSHMOG_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data")
