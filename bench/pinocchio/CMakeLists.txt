# The peer benchmark: lindelta vs Pinocchio vs a naive dynamic-size baseline.
# Built only when Pinocchio is available (tools/pinocchio/setup.sh).
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/oracle/pinocchio ${CMAKE_CURRENT_BINARY_DIR}/pinocchio-delta)
if(LINDELTA_PINOCCHIO_FOUND)
  add_executable(bench_peer bench_peer.cpp)
  target_link_libraries(bench_peer PRIVATE lindelta::model lindelta::trajectory lindelta_test_support lindelta_pinocchio_delta
    benchmark::benchmark lindelta_warnings)
else()
  message(STATUS "lindelta: bench_peer not built: ${LINDELTA_PINOCCHIO_REASON}")
endif()
# The simulated robot's cost per control period, sim.engine lindelta vs pinocchio.
if(TARGET lindelta_sim_pinocchio)
  add_executable(bench_plant bench_plant.cpp)
  target_link_libraries(bench_plant PRIVATE lindelta::sim_pinocchio lindelta_test_sim_cycle benchmark::benchmark
    lindelta_warnings)
endif()
