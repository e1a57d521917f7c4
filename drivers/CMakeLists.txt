# Drivers for the real cell: the UR5 (RTDE, Dashboard, script port and the project's URScript
# control program), the Robotiq 2F-85 (Modbus RTU), and cameras (issue 6).
foreach(pushmog_driver IN ITEMS ur robotiq camera)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${pushmog_driver}/CMakeLists.txt)
    add_subdirectory(${pushmog_driver})
  endif()
endforeach()
