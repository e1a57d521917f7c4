# The wire contract: JSON <-> planner types, validation with JSON pointers, input limits.
add_library(pushmog_api STATIC
  src/errors.cpp
  src/json_text.cpp
  src/scene_request.cpp
  src/scene_json.cpp
  src/plan_json.cpp
)
target_include_directories(pushmog_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushmog_api PUBLIC pushmog_planner nlohmann_json::nlohmann_json)
