# The camera sources against real files, the simulated cell's snapshot endpoint over loopback
# and a missing device; the Dashboard client against the simulated Dashboard server.

function(pushmog_camera_suite name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES TIMEOUT 60 DISCOVERY_TIMEOUT 60)
endfunction()

pushmog_camera_suite(camera_test file_camera_test.cpp camera_uri_test.cpp video_capture_camera_test.cpp)
target_link_libraries(camera_test PRIVATE pushmog_camera)

pushmog_camera_suite(snapshot_camera_test snapshot_camera_test.cpp)
target_link_libraries(snapshot_camera_test PRIVATE pushmog_camera pushmog_sim_camera_endpoint PkgConfig::HTTPLIB)
# The scene builders only (header-only): the rest of the test support needs CGAL.
target_include_directories(snapshot_camera_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

pushmog_camera_suite(dashboard_test dashboard_test.cpp)
target_link_libraries(dashboard_test PRIVATE pushmog_dashboard pushmog_sim_dashboard)
