# The Robotiq 2F-85 driver: register codec, fault decoding, opening calibration (pure), and the
# Modbus RTU/TCP client over libmodbus (issue 6).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)

add_library(pushmog_robotiq STATIC
  src/errors.cpp
  src/faults.cpp
  src/registers.cpp
  src/calibration.cpp
  src/modbus_link.cpp
  src/gripper.cpp
)
target_include_directories(pushmog_robotiq PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushmog_robotiq PRIVATE PkgConfig::MODBUS)
