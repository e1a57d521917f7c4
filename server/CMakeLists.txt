# pushmog-server: the planning service (cpp-httplib routes over the api/ contract).
add_library(pushmog_server STATIC
  src/bearer_auth.cpp
  src/config.cpp
  src/connection_server.cpp
  src/http_hooks.cpp
  src/inflight_limit.cpp
  src/log.cpp
  src/metrics_registry.cpp
  src/perception_routes.cpp
  src/planning_routes.cpp
  src/request_body.cpp
  src/problem.cpp
  src/request_id.cpp
  src/route_table.cpp
  src/routes.cpp
  src/server.cpp
  src/service.cpp
  src/token_source.cpp
)
target_include_directories(pushmog_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushmog_server PUBLIC pushmog_api PRIVATE pushmog_openapi PkgConfig::HTTPLIB)
target_compile_definitions(pushmog_server PRIVATE PUSHMOG_VERSION="${PROJECT_VERSION}"
                                                  PUSHMOG_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

add_executable(pushmog-server src/main.cpp)
target_link_libraries(pushmog-server PRIVATE pushmog_server CLI11::CLI11)
