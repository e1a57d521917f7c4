# The simulated Robotiq 2F-85: the device's behaviour (GripperModel), the backend that says
# where the fingers meet an object, and its Modbus RTU (pty) and Modbus TCP servers (issue 6).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)

add_library(pushmog_sim_gripper STATIC
  src/backend.cpp
  src/gripper_model.cpp
  src/link_control.cpp
  src/modbus_responder.cpp
  src/pty_transport.cpp
  src/tcp_transport.cpp
  src/simulated_gripper.cpp
)
target_include_directories(pushmog_sim_gripper PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushmog_sim_gripper PUBLIC pushmog_robotiq PRIVATE PkgConfig::MODBUS Threads::Threads)
