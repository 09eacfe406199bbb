lindelta_add_test(test_run
  SOURCES test_run_moves.cpp test_run.cpp test_run_faults.cpp test_run_full_disk.cpp test_record.cpp test_output_dir.cpp test_lifecycle.cpp test_run_supervision.cpp test_run_rates.cpp
  LIBS lindelta::run)
# Replacing malloc does not mix with the sanitizers' allocator: not built there.
if(NOT LINDELTA_SANITIZE)
  lindelta_add_test(test_run_alloc
    SOURCES test_run_alloc.cpp
    LIBS lindelta_test_sim_cycle lindelta_count_allocations
    LABELS nosan)
  target_compile_definitions(test_run_alloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  lindelta_add_test(test_stream_alloc
    SOURCES test_stream_alloc.cpp
    LIBS lindelta::run lindelta_count_allocations
    LABELS nosan)
  target_compile_definitions(test_stream_alloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  # 10⁶ unpaced cycles of a whole run: flat resident set, no allocation in the cycle (~20 s).
  lindelta_add_test(test_soak
    SOURCES test_soak.cpp
    LIBS lindelta::run lindelta_count_allocations
    LABELS soak nosan
    TIMEOUT 180)
endif()
# Every fault class × every phase × both modes on the in-process bus.
lindelta_add_test(test_fault_matrix
  SOURCES test_fault_matrix.cpp
  LIBS lindelta::run)
# Real signals to a real lindelta_ctrl process, one per phase.
if(TARGET lindelta_ctrl)
  lindelta_add_test(test_run_signals
    SOURCES test_signals.cpp
    LIBS lindelta::run)
  target_compile_definitions(test_run_signals PRIVATE LINDELTA_CTRL="$<TARGET_FILE:lindelta_ctrl>")
  add_dependencies(test_run_signals lindelta_ctrl)
endif()
# `run --bus-log` of a real lindelta_ctrl process, read back (and by can-utils' log2long).
if(TARGET lindelta_ctrl)
  lindelta_add_test(test_run_bus_log
    SOURCES test_bus_log.cpp
    LIBS lindelta::run)
  target_compile_definitions(test_run_bus_log PRIVATE LINDELTA_CTRL="$<TARGET_FILE:lindelta_ctrl>")
  add_dependencies(test_run_bus_log lindelta_ctrl)
endif()
