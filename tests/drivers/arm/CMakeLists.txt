# UrArm against the simulated controller (RTDE server, emulated control program, script port).
find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(ur_arm_test ur_arm_test.cpp)
target_link_libraries(ur_arm_test PRIVATE pushmog_ur_arm pushmog_sim_rtde pushmog_sim_program GTest::gtest
                                          GTest::gtest_main)
gtest_discover_tests(ur_arm_test PROPERTIES TIMEOUT 60)
