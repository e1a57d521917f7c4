# The physics bench: the planner's plans executed in MuJoCo, closed loop (issue 4).
add_subdirectory(world)
add_subdirectory(bench)
