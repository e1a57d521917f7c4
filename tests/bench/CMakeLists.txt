find_package(benchmark REQUIRED)
add_executable(planner_bench planner_bench.cpp)
target_link_libraries(planner_bench PRIVATE pushmog_planner benchmark::benchmark)
