# The whole simulated cell (sim/cell/process): in-process against the project's clients, every
# fault through the control endpoint, and the pushmog-sim executable under a shell script.
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
include(GoogleTest)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_executable(simulated_cell_test simulated_cell_test.cpp)
target_link_libraries(simulated_cell_test PRIVATE pushmog_sim_cell pushmog_ur_arm pushmog_dashboard pushmog_robotiq
                                                  pushmog_camera PkgConfig::HTTPLIB GTest::gtest GTest::gtest_main)
target_include_directories(simulated_cell_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
gtest_discover_tests(simulated_cell_test PROPERTIES TIMEOUT 60 LABELS cell DISCOVERY_TIMEOUT 60)

add_test(NAME pushmog_sim_process_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pushmog_sim_process_test.sh $<TARGET_FILE:pushmog-sim>)
set_tests_properties(pushmog_sim_process_test PROPERTIES TIMEOUT 60 LABELS cell)
