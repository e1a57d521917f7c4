# The simulated UR controller: the shared controller state and the RTDE server that serves it.
add_library(pushmog_sim_rtde STATIC
  src/controller_state.cpp
  src/rtde_field_map.cpp
  src/rtde_input_ownership.cpp
  src/rtde_session.cpp
  src/rtde_server.cpp
)
target_include_directories(pushmog_sim_rtde PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pushmog_sim_rtde PUBLIC pushmog_rtde)
