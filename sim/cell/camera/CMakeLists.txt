# The simulated cell's camera: a loopback HTTP snapshot endpoint over a pluggable frame
# provider (by default the simulated camera's rendering of a scene), with fault injection.
add_library(pushmog_sim_camera_endpoint STATIC
  src/scene_frame_provider.cpp
  src/snapshot_endpoint.cpp
)
target_include_directories(pushmog_sim_camera_endpoint PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushmog_sim_camera_endpoint PUBLIC pushmog_sim_camera pushmog_perception
                                                  PRIVATE PkgConfig::HTTPLIB)

