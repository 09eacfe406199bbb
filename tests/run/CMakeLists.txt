lindelta_add_test(test_run
  SOURCES test_run_moves.cpp test_run.cpp test_run_faults.cpp test_run_full_disk.cpp test_record.cpp test_output_dir.cpp test_lifecycle.cpp test_run_supervision.cpp test_run_rates.cpp
  LIBS lindelta_run)
# Replacing malloc does not mix with the sanitizers' allocator: not built there.
if(NOT LINDELTA_SANITIZE)
  lindelta_add_test(test_run_alloc
    SOURCES test_run_alloc.cpp
    LIBS lindelta_test_sim_cycle lindelta_count_allocations
    LABELS nosan)
  target_compile_definitions(test_run_alloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  lindelta_add_test(test_stream_alloc
    SOURCES test_stream_alloc.cpp
    LIBS lindelta_run lindelta_count_allocations
    LABELS nosan)
  target_compile_definitions(test_stream_alloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  # 10⁶ unpaced cycles of a whole run: flat resident set, no allocation in the cycle (~20 s).
  lindelta_add_test(test_soak
    SOURCES test_soak.cpp
    LIBS lindelta_run lindelta_count_allocations
    LABELS soak nosan
    TIMEOUT 180)
endif()
# Every fault class × every phase × both modes on the in-process bus.
lindelta_add_test(test_fault_matrix
  SOURCES test_fault_matrix.cpp
  LIBS lindelta_run)
# The same matrix on the Pinocchio machine (sim.engine: pinocchio; required where
# Pinocchio is set up: tests/sim_pinocchio fails without it).
if(TARGET lindelta_sim_pinocchio)
  lindelta_add_test(test_fault_matrix_pinocchio
    SOURCES test_fault_matrix.cpp
    LIBS lindelta_run lindelta::sim_pinocchio
    LABELS oracle nosan)
  target_compile_definitions(test_fault_matrix_pinocchio PRIVATE LINDELTA_TEST_PINOCCHIO_ENGINE)
endif()
# A real lindelta_ctrl process: real signals, one per phase (signals), and its
# `run --bus-log` read back, also by can-utils' log2long (bus_log).
if(TARGET lindelta_ctrl)
  foreach(t signals bus_log)
    lindelta_add_test(test_run_${t}
      SOURCES test_${t}.cpp
      LIBS lindelta_run)
    target_compile_definitions(test_run_${t} PRIVATE LINDELTA_CTRL="$<TARGET_FILE:lindelta_ctrl>")
    add_dependencies(test_run_${t} lindelta_ctrl)
  endforeach()
endif()
lindelta_add_test(test_run_homing
  SOURCES test_run_homing.cpp
  LIBS lindelta_run)
