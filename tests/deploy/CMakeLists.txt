# Deployment files (docker/): checked without a container engine, against the binaries the images copy
# (their shared libraries, their flags and variables) and the build tree's layout.
if(TARGET pushmog-server AND TARGET pushmog-sim AND TARGET pushmog-cell AND TARGET pushmog)
  add_test(NAME deploy_test
           COMMAND ${PUSHMOG_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/deploy_test.py
                   --source ${PROJECT_SOURCE_DIR} --binary-dir ${PROJECT_BINARY_DIR}
                   --server $<TARGET_FILE:pushmog-server> --sim $<TARGET_FILE:pushmog-sim>
                   --cell $<TARGET_FILE:pushmog-cell> --cli $<TARGET_FILE:pushmog>)
  set_tests_properties(deploy_test PROPERTIES LABELS deploy TIMEOUT 120)
endif()
