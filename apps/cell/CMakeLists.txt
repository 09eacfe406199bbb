# The resident controller of `lindelta_ctrl serve` (issue 21): the cycle
# thread around lindelta::controller, the cell thread answering lindelta::serve
# calls, the planner, the rotated record. App-only like apps/run: built for the
# program and the tests, never installed or exported.
find_package(fmt REQUIRED)
add_library(lindelta_cell STATIC
  src/warp.cpp src/jog.cpp src/cell_target.cpp src/messages.cpp src/cycle.cpp src/cycle_publish.cpp
  src/record_files.cpp src/cell.cpp src/cell_publish.cpp src/cell_methods.cpp src/cell_power.cpp src/cell_motion.cpp
  src/cell_jobs.cpp src/cell_robot.cpp)
target_include_directories(lindelta_cell PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lindelta_cell PUBLIC lindelta::controller lindelta::serve lindelta::config lindelta::sim
  lindelta::trajectory lindelta::rt lindelta::can
  PRIVATE lindelta_run ruckig::ruckig fmt::fmt lindelta_warnings)
