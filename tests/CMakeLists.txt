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
endif()
if(PUSHMOG_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(PUSHMOG_BUILD_TESTS)
  add_test(NAME cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:pushmog>
           ${CMAKE_CURRENT_SOURCE_DIR}/data)
  set_tests_properties(cli_test PROPERTIES TIMEOUT 120)
endif()
