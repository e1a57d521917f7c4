# Robotiq 2F-85 driver and simulated gripper tests (issue 6): codec and calibration, the
# simulator's behaviour on a hand-driven clock, the reference frames byte for byte in both
# directions, client against simulator over a pty and TCP, and pymodbus as an outside peer.
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
include(GoogleTest)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)

function(pushmog_robotiq_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pushmog_robotiq pushmog_sim_gripper PkgConfig::MODBUS Threads::Threads
                                        GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES TIMEOUT 60 LABELS robotiq DISCOVERY_TIMEOUT 60)
endfunction()

pushmog_robotiq_test(robotiq_registers_test registers_test.cpp)
pushmog_robotiq_test(robotiq_gripper_model_test gripper_model_test.cpp)
pushmog_robotiq_test(robotiq_client_frames_test client_frames_test.cpp)
pushmog_robotiq_test(robotiq_sim_frames_test sim_frames_test.cpp)
pushmog_robotiq_test(robotiq_client_sim_test client_sim_test.cpp)

add_executable(robotiq_sim_gripper_peer sim_gripper_peer.cpp)
target_link_libraries(robotiq_sim_gripper_peer PRIVATE pushmog_sim_gripper)
# Debian's interpreter explicitly: a pyenv python3 earlier in PATH has no pymodbus.
add_test(NAME robotiq_pymodbus_peer_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/pymodbus_peer_test.py
                 $<TARGET_FILE:robotiq_sim_gripper_peer>)
set_tests_properties(robotiq_pymodbus_peer_test PROPERTIES TIMEOUT 60 LABELS robotiq)
