find_package(fmt REQUIRED)
lindelta_add_test(test_calibrate
  SOURCES test_calibrate.cpp
  LIBS lindelta::calibrate fmt::fmt)
lindelta_add_test(test_calibrate_error_model
  SOURCES test_error_model.cpp
  LIBS lindelta::calibrate fmt::fmt)
# Not a test: writes a simulated machine as built (config/calib/machine.yaml).
add_executable(calibrate_make_machine make_machine.cpp)
target_link_libraries(calibrate_make_machine PRIVATE lindelta::calibrate fmt::fmt lindelta_warnings)
lindelta_add_test(test_calibrate_oracle
  SOURCES test_scipy_oracle.cpp
  LIBS lindelta::calibrate fmt::fmt
  LABELS oracle)
lindelta_add_test(test_calibrate_measurements
  SOURCES test_measurements.cpp
  LIBS lindelta::calibrate fmt::fmt)
lindelta_add_test(test_calibrate_write
  SOURCES test_write.cpp
  LIBS lindelta::calibrate fmt::fmt)
lindelta_add_test(test_calibrate_trajectory
  SOURCES test_trajectory.cpp
  LIBS lindelta::calibrate fmt::fmt)
lindelta_add_test(test_calibrate_tracker
  SOURCES test_tracker.cpp
  LIBS lindelta::calibrate lindelta::sim lindelta::config fmt::fmt)
# Replacing malloc does not mix with the sanitizers' allocator: not built there.
if(NOT LINDELTA_SANITIZE)
  lindelta_add_test(test_calibrate_cycle_alloc
    SOURCES test_cycle_alloc.cpp
    LIBS lindelta::calibrate lindelta_count_allocations
    LABELS nosan)
endif()
if(TARGET lindelta_ctrl)
  add_test(NAME calibrate.cli_campaign COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_campaign.sh $<TARGET_FILE:lindelta_ctrl> ${PROJECT_SOURCE_DIR})
  set_tests_properties(calibrate.cli_campaign PROPERTIES LABELS "cli" TIMEOUT 300)
  # The same campaign on the machine integrated by Pinocchio (sim.engine: pinocchio).
  if(TARGET lindelta_sim_pinocchio)
    add_test(NAME calibrate.cli_campaign_pinocchio
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_campaign.sh $<TARGET_FILE:lindelta_ctrl> ${PROJECT_SOURCE_DIR} pinocchio)
    set_tests_properties(calibrate.cli_campaign_pinocchio PROPERTIES LABELS "cli;oracle;nosan" TIMEOUT 300)
  endif()
endif()
