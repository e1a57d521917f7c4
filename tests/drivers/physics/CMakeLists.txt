# The simulated cell in physics (issue 7): the default layout's reach, the arm driving the
# world's hand, the gripper's fingers as the world's pads, scripted trips ending in the bin or
# dropped, and pushmog-sim in physics mode as a process.
find_package(GTest REQUIRED)
include(GoogleTest)

function(pushmog_physics_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE pushmog_sim_physics ${ARGN} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  gtest_discover_tests(${name} PROPERTIES TIMEOUT 60 LABELS physics DISCOVERY_TIMEOUT 30)
endfunction()

pushmog_physics_test(cell_layout_test)
pushmog_physics_test(physics_cell_test pushmog_sim_cell pushmog_ur_arm pushmog_robotiq pushmog_perception)

add_test(NAME pushmog_sim_physics_process_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pushmog_sim_physics_test.sh $<TARGET_FILE:pushmog-sim>
                 ${PROJECT_SOURCE_DIR}/tests/data/scene-small.json)
set_tests_properties(pushmog_sim_physics_process_test PROPERTIES TIMEOUT 60 LABELS physics)
