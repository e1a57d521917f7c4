# pushmog_client: the C++ client library of the planning service (the cell controller uses it).
add_library(pushmog_client STATIC
  src/client_options.cpp
  src/errors.cpp
  src/planning_client.cpp
  src/render_target.cpp
  src/request_body.cpp
  src/request_ids.cpp
  src/response.cpp
  src/retry_policy.cpp
)
target_include_directories(pushmog_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# httplib stays out of the public headers: callers see nlohmann::json and std types only.
target_link_libraries(pushmog_client PUBLIC nlohmann_json::nlohmann_json PRIVATE PkgConfig::HTTPLIB)
