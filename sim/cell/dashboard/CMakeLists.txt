# The simulated UR Dashboard server, over the controller's modes that the simulated RTDE
# server can share. The modes are the UR driver's enums (a header-only part of drivers/ur), so
# that both simulated ports and both clients speak one type.
find_package(Threads REQUIRED)
add_library(pushmog_sim_dashboard STATIC
  src/controller_modes.cpp
  src/dashboard_commands.cpp
  src/dashboard_server.cpp
)
target_include_directories(pushmog_sim_dashboard PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                        ${PROJECT_SOURCE_DIR}/drivers/ur/include)
target_link_libraries(pushmog_sim_dashboard PUBLIC Threads::Threads PRIVATE pushmog_dashboard)
