# The cell controller: its loop against fakes, its configuration, frames and actions (issue 7).
# `ctest -L cell` runs them; the end-to-end runs against pushmog-sim are tests/e2e.
set_property(DIRECTORY PROPERTY LABELS cell)
pushmog_unit_test(cell_run_test cell_run_test.cpp)
target_link_libraries(cell_run_test PRIVATE pushmog_cell)
pushmog_unit_test(cell_parts_test cell_parts_test.cpp)
target_link_libraries(cell_parts_test PRIVATE pushmog_cell)
target_compile_definitions(cell_parts_test PRIVATE
  PUSHMOG_CELL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/clients/cell-controller/config")
