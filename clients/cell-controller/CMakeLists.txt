# pushmog-cell: the cell controller (issue 7). The library holds everything but main, so that
# the tests drive the run with fakes and the real adapters alike.
add_library(pushmog_cell STATIC
  src/cell_config.cpp
  src/cell_devices.cpp
  src/cell_run.cpp
  src/group_fusion.cpp
  src/group_match.cpp
  src/plan_view.cpp
  src/planning_request.cpp
  src/run_report.cpp
  src/table_frame.cpp
  src/trip_actions.cpp
  src/camera_source.cpp
  src/local_perception.cpp
  src/robotiq_cell_gripper.cpp
  src/service_planner.cpp
  src/ur_cell_arm.cpp)
target_include_directories(pushmog_cell PUBLIC include)
target_link_libraries(pushmog_cell
  PUBLIC pushmog_planner pushmog_api pushmog_camera pushmog_ur_frames nlohmann_json::nlohmann_json
  PRIVATE pushmog_ur_arm pushmog_robotiq pushmog_perception pushmog_client)

add_executable(pushmog-cell src/main.cpp)
target_link_libraries(pushmog-cell PRIVATE pushmog_cell CLI11::CLI11)
