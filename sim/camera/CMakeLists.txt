# The simulated camera: scenes drawn as images (and depth) for perception's tests and the
# closed loop. OpenCV stays inside: the interface speaks perception's plain image types.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc aruco)
add_library(pushmog_sim_camera STATIC
  src/scene_renderer.cpp
  src/markers.cpp
  src/palette.cpp
)
target_include_directories(pushmog_sim_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(pushmog_sim_camera SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(pushmog_sim_camera PUBLIC pushmog_perception PRIVATE opencv_core opencv_imgproc opencv_aruco)
