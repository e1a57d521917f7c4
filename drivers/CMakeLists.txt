# Drivers for the real cell: the UR5 (RTDE, Dashboard, script port and the project's URScript
# control program), the Robotiq 2F-85 (Modbus RTU), and cameras (issue 6).
add_subdirectory(ur)
add_subdirectory(robotiq)
add_subdirectory(camera)
