# The simulated table (MuJoCo lives here only): model building, execution of plan steps,
# observation.
find_package(mujoco REQUIRED)

add_library(pushmog_sim_world STATIC
  src/physics_params.cpp
  src/mjcf_builder.cpp
  src/mujoco_model.cpp
  src/motion_profile.cpp
  src/sim_world.cpp
  src/disturbance.cpp
  src/observer.cpp
  src/actions.cpp
)
target_include_directories(pushmog_sim_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushmog_sim_world PUBLIC pushmog_planner mujoco::mujoco)
