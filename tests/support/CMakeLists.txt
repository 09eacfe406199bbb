# What tests and benchmarks share (included from the top level when either is
# built): the perturbed robot, the model checks and the paper-form baseline
# (lindelta_test_support), the control cycle on the simulated robot
# (lindelta_test_sim_cycle) and the allocation counter (lindelta_count_allocations).
# Includes read "support/<file>.hpp".
add_library(lindelta_test_support STATIC robots.cpp naive_dynamics.cpp)
target_include_directories(lindelta_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(lindelta_test_support PUBLIC lindelta::model lindelta::trajectory PRIVATE lindelta_warnings)

if(TARGET lindelta_run)
  add_library(lindelta_test_sim_cycle INTERFACE)  # sim_cycle_fixture.hpp
  target_link_libraries(lindelta_test_sim_cycle INTERFACE lindelta_test_support lindelta_run)
  target_compile_definitions(lindelta_test_sim_cycle INTERFACE LINDELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Replaces malloc and operator new for the whole binary: an object library, so
# it is linked into the allocation tests only, and never with a sanitizer (its
# allocator must own malloc).
if(NOT LINDELTA_SANITIZE)
  add_library(lindelta_count_allocations OBJECT count_allocations.cpp)
  target_include_directories(lindelta_count_allocations PUBLIC ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(lindelta_count_allocations PRIVATE lindelta_warnings)
endif()
