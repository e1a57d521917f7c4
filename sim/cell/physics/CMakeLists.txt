# The simulated cell in physics (issue 7): the MuJoCo world (sim/world) behind the cell's arm,
# gripper and camera, and the cell's default layout (table placement, home).
find_package(nlohmann_json 3.11 REQUIRED)

add_library(pushmog_sim_physics STATIC
  src/table_placement.cpp
  src/cell_layout.cpp
  src/world_summary.cpp
  src/physics_table.cpp
  src/physics_arm.cpp
  src/physics_gripper_backend.cpp
  src/world_frame_provider.cpp
)
target_include_directories(pushmog_sim_physics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushmog_sim_physics
  PUBLIC pushmog_sim_world pushmog_sim_program pushmog_sim_gripper pushmog_sim_camera_endpoint
         nlohmann_json::nlohmann_json
  PRIVATE pushmog_ur_frames)
