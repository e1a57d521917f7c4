# The only CGAL translation unit: exact predicates for untrusted input and the tests' oracle.
add_library(pushmog_geometry_exact STATIC geometry/exact_geometry.cpp)
target_include_directories(pushmog_geometry_exact PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushmog_geometry_exact PRIVATE CGAL::CGAL)
# CGAL's own headers trip -Wconversion/-Wshadow; the interface is ours and stays clean.
target_compile_options(pushmog_geometry_exact PRIVATE -Wno-conversion -Wno-shadow -Wno-nonnull)

add_library(pushmog_planner STATIC
  geometry/geometry.cpp
  geometry/gripper.cpp
  scene/scene.cpp
  scene/scene_generator.cpp
  scene/spatial_grid.cpp
  scene/world.cpp
  clustering/clustering.cpp
  push/fork_push.cpp
  grasp/squeeze.cpp
  grasp/grasp_planner.cpp
  policy/params.cpp
  policy/policy.cpp
)
target_include_directories(pushmog_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushmog_planner PRIVATE pushmog_geometry_exact)
