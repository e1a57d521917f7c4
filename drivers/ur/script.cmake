# The script client and the project's URScript control program, compiled in as text.
set(pushmog_control_script ${CMAKE_CURRENT_LIST_DIR}/scripts/pushmog_control.script)
set(pushmog_control_script_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/control_program.cpp)
file(READ ${pushmog_control_script} pushmog_control_script_text)
configure_file(${CMAKE_CURRENT_LIST_DIR}/src/control_program.cpp.in ${pushmog_control_script_cpp} @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${pushmog_control_script})
add_library(pushmog_ur_script STATIC ${CMAKE_CURRENT_LIST_DIR}/src/script_client.cpp ${pushmog_control_script_cpp})
target_include_directories(pushmog_ur_script PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
