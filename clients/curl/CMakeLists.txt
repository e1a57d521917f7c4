# The curl examples (one POSIX shell script per route), each run against the real pushmog-server
# with and without a bearer token (bash, curl, jq).
add_test(NAME curl_examples COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/examples_test.sh $<TARGET_FILE:pushmog-server>)
set_tests_properties(curl_examples PROPERTIES LABELS "integration;client" TIMEOUT 300)
