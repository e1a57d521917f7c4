# The only CGAL translation unit: exact predicates for untrusted input and the tests' oracle.
add_library(pushmog_geometry_exact STATIC geometry/exact_geometry.cpp)
target_include_directories(pushmog_geometry_exact PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushmog_geometry_exact PRIVATE CGAL::CGAL)
# CGAL's own headers trip -Wconversion/-Wshadow; the interface is ours and stays clean.
target_compile_options(pushmog_geometry_exact PRIVATE -Wno-conversion -Wno-shadow -Wno-nonnull)
if(PUSHMOG_SANITIZE)
  # CGAL's own undefined behaviour, by design (see the list): the only TU that includes CGAL.
  target_compile_options(pushmog_geometry_exact PRIVATE
                         -fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/scripts/sanitizer-ignorelist.txt)
endif()

# The shipped lift predictor (planner/data/lift_model.json, written by pushmog-train-lift)
# compiled in as C++ initialisers: default_lift_model() reads no file. Debian's own python3.
find_program(PUSHMOG_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
set(pushmog_lift_model_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/default_lift_model.cpp)
add_custom_command(
  OUTPUT ${pushmog_lift_model_cpp}
  COMMAND ${PUSHMOG_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tools/lift_model_to_cpp.py
          ${CMAKE_CURRENT_SOURCE_DIR}/data/lift_model.json ${pushmog_lift_model_cpp}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/lift_model.json ${CMAKE_CURRENT_SOURCE_DIR}/tools/lift_model_to_cpp.py
          ${PROJECT_SOURCE_DIR}/api/tools/cpp_source.py
  COMMENT "Embedding planner/data/lift_model.json"
  VERBATIM)

add_library(pushmog_planner STATIC
  geometry/geometry.cpp
  geometry/camera_model.cpp
  geometry/gripper.cpp
  scene/scene.cpp
  scene/scene_generator.cpp
  scene/spatial_grid.cpp
  scene/world.cpp
  scene/footprint_separation.cpp
  scene/position_fusion.cpp
  clustering/clustering.cpp
  push/fork_push.cpp
  grasp/squeeze.cpp
  grasp/grasp_planner.cpp
  gather/chain_contacts.cpp
  gather/pair_grasp.cpp
  gather/pair_layout.cpp
  gather/pair_matching.cpp
  grasp/lift_features.cpp
  grasp/lift_model.cpp
  ${pushmog_lift_model_cpp}
  policy/params.cpp
  policy/policy.cpp
)
target_include_directories(pushmog_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushmog_planner PRIVATE pushmog_geometry_exact)

# Perception: images to object maps. The only planner part that sees OpenCV, behind the plain
# value types of pushmog/planner/perception.hpp.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco)
add_library(pushmog_perception STATIC
  perception/image_codec.cpp
  perception/calibration.cpp
  perception/table_model.cpp
  perception/region_split.cpp
  perception/outline_fit.cpp
  perception/parallax.cpp
  perception/perceive.cpp
  perception/mask_geometry.cpp
)
target_include_directories(pushmog_perception PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(pushmog_perception SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(pushmog_perception PUBLIC pushmog_planner PRIVATE opencv_core opencv_imgproc opencv_imgcodecs
                                                                           opencv_calib3d opencv_aruco)

# Drawings of plans (SVG, and PNG through OpenCV): what the render route, the CLI and the
# bench's frames show. Pure functions of the plan and its scene.
add_library(pushmog_drawing STATIC
  drawing/plan_drawing.cpp
  drawing/svg_writer.cpp
  drawing/png_writer.cpp
)
target_include_directories(pushmog_drawing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(pushmog_drawing SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(pushmog_drawing PUBLIC pushmog_planner PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
