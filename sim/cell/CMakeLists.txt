# The simulated cell (pushmog-sim): servers that speak the UR controller's and the Robotiq
# gripper's exact protocols, and the camera's snapshot endpoint (issue 6); physics/ puts the
# MuJoCo world behind them (issue 7).
add_subdirectory(ur)
add_subdirectory(robotiq)
add_subdirectory(dashboard)
add_subdirectory(camera)
add_subdirectory(program)
add_subdirectory(physics)
add_subdirectory(process)
