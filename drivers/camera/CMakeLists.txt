# Cameras: one interface, and sources for recorded files, V4L2 devices and FFmpeg streams
# (OpenCV's VideoCapture), and HTTP snapshot URLs (cpp-httplib). OpenCV and httplib stay
# inside: the interface speaks perception's plain image types.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio)
add_library(pushmog_camera STATIC
  src/camera.cpp
  src/frame_decoding.cpp
  src/frame_files.cpp
  src/file_camera.cpp
  src/device_thread.cpp
  src/video_capture_camera.cpp
  src/multipart.cpp
  src/http_camera.cpp
  src/camera_uri.cpp
)
target_include_directories(pushmog_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(pushmog_camera SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(pushmog_camera PUBLIC pushmog_perception
                                     PRIVATE opencv_core opencv_imgproc opencv_videoio PkgConfig::HTTPLIB)
