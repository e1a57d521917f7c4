# The Dashboard client (port 29999), kept apart from pushmog_rtde so that either builds alone.
find_package(Threads REQUIRED)
add_library(pushmog_dashboard STATIC
  ${CMAKE_CURRENT_LIST_DIR}/src/dashboard_modes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/dashboard_socket.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/dashboard_client.cpp
)
target_include_directories(pushmog_dashboard PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(pushmog_dashboard PUBLIC Threads::Threads)
