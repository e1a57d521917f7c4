# The simulated cell (pushmog-sim): servers that speak the UR controller's and the Robotiq
# gripper's exact protocols, and the camera's snapshot endpoint (issue 6).
foreach(pushmog_part IN ITEMS ur robotiq dashboard camera program)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${pushmog_part}/CMakeLists.txt)
    add_subdirectory(${pushmog_part})
  endif()
endforeach()
