find_package(GTest REQUIRED)
include(GoogleTest)

# The independent plan checker the property tests share (exact CGAL geometry).
add_library(pushmog_test_support STATIC support/plan_invariants.cpp)
target_include_directories(pushmog_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(pushmog_test_support PUBLIC pushmog_planner pushmog_geometry_exact)

# One executable per suite; ctest runs each test case with a timeout so that a hang fails fast.
function(pushmog_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pushmog_planner pushmog_test_support GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES TIMEOUT 300 DISCOVERY_TIMEOUT 60)
endfunction()

if(PUSHMOG_BUILD_TESTS)
  add_subdirectory(unit)
  add_subdirectory(drivers)
  add_subdirectory(cell)
  add_subdirectory(e2e)
  add_subdirectory(load)
  add_subdirectory(deploy)
  add_subdirectory(browser)
endif()
if(PUSHMOG_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(PUSHMOG_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(PUSHMOG_BUILD_TESTS)
  add_test(NAME cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:pushmog>
           ${CMAKE_CURRENT_SOURCE_DIR}/data)
  set_tests_properties(cli_test PROPERTIES TIMEOUT 120)
endif()

# Black-box tests of the real pushmog-server on a free loopback port (bash, curl, jq; the
# contract test also node and npm). Registered only once the server target exists.
if(PUSHMOG_BUILD_TESTS AND TARGET pushmog-server)
  set(pushmog_itest_dir ${CMAKE_CURRENT_SOURCE_DIR}/integration)
  foreach(pushmog_itest IN ITEMS routes cli_equivalence bad_input concurrency hardening)
    add_test(NAME integration_${pushmog_itest}
             COMMAND ${pushmog_itest_dir}/${pushmog_itest}_test.sh $<TARGET_FILE:pushmog-server>
                     $<TARGET_FILE:pushmog> ${CMAKE_CURRENT_SOURCE_DIR}/data)
    set_tests_properties(integration_${pushmog_itest} PROPERTIES TIMEOUT 300 LABELS integration)
  endforeach()
  # npm ci installs the pinned validators (contract/package-lock.json) once into the build tree.
  add_test(NAME integration_contract
           COMMAND ${pushmog_itest_dir}/contract_test.sh $<TARGET_FILE:pushmog-server>
                   $<TARGET_FILE:pushmog> ${CMAKE_CURRENT_SOURCE_DIR}/data
                   ${CMAKE_CURRENT_BINARY_DIR}/integration/contract-node)
  set_tests_properties(integration_contract PROPERTIES TIMEOUT 600 LABELS "integration;contract")
endif()
