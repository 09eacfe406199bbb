# Planning time of one pick-and-place cycle, both profiles, beside TOPP-RA on the
# same paths and grids (its C++ library from PyPI, tools/toppra/setup.sh), and the
# cycles per minute of the standard cycle (time-optimal, jerk-limited, and a
# kinematic planner with the largest constant Cartesian limits valid everywhere), and the time to
# plan and check a job of N cycles before moving (flat in N).
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/toppra/peer ${CMAKE_CURRENT_BINARY_DIR}/toppra-peer)
if(LINDELTA_TOPPRA_FOUND)
  add_executable(bench_motion bench_motion.cpp)
  target_link_libraries(bench_motion PRIVATE lindelta::trajectory lindelta::control lindelta_toppra_peer benchmark::benchmark
    benchmark::benchmark_main lindelta_warnings)
else()
  message(STATUS "lindelta: bench_motion not built: ${LINDELTA_TOPPRA_REASON}")
endif()
