# `pushmog`: plan a scene file and draw its plan, generate and render scenes, print a demo plan.
add_executable(pushmog main.cpp commands.cpp text_io.cpp)
target_link_libraries(pushmog PRIVATE pushmog_api pushmog_drawing pushmog_sim_camera CLI11::CLI11)
