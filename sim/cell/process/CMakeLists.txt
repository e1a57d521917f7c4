# The simulated cell as one process (pushmog-sim): every simulated part of the cell owned and
# wired by SimulatedCell, the bridge between the Dashboard's modes and the RTDE state, and the
# fault control endpoint.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_library(pushmog_sim_cell STATIC
  src/modes_bridge.cpp
  src/simulated_cell.cpp
  src/fault_endpoint.cpp
)
target_include_directories(pushmog_sim_cell PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushmog_sim_cell
  PUBLIC pushmog_sim_rtde pushmog_sim_program pushmog_sim_dashboard pushmog_sim_gripper pushmog_sim_camera_endpoint
         pushmog_sim_physics pushmog_planner nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE PkgConfig::HTTPLIB pushmog_dashboard)

add_executable(pushmog-sim src/main.cpp)
target_link_libraries(pushmog-sim PRIVATE pushmog_sim_cell pushmog_api CLI11::CLI11)
