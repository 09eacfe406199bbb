find_package(fmt REQUIRED)
lindelta_add_test(test_regressor
  SOURCES test_regressor.cpp
  LIBS lindelta::model)
# Replacing malloc does not mix with the sanitizers' allocator: not built there.
if(NOT LINDELTA_SANITIZE)
  lindelta_add_test(test_regressor_alloc
    SOURCES test_regressor_alloc.cpp
    LIBS lindelta::model lindelta::trajectory lindelta_count_allocations
    LABELS nosan)
  target_compile_definitions(test_regressor_alloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
endif()
lindelta_add_test(test_identify_oracle
  SOURCES test_scipy_oracle.cpp
  LIBS lindelta::identify fmt::fmt
  LABELS oracle)
lindelta_add_test(test_identify
  SOURCES test_identify.cpp
  LIBS lindelta::identify)
# Both binaries' tests share one 150-s simulated excitation run: one process each.
lindelta_add_test(test_identify_sim ONE_PROCESS
  SOURCES test_identify_sim.cpp
  LIBS lindelta::identify lindelta_run)
# The same against the Pinocchio machine (sim.engine: pinocchio).
if(TARGET lindelta_sim_pinocchio)
  lindelta_add_test(test_identify_sim_pinocchio ONE_PROCESS
    SOURCES test_identify_sim.cpp
    LIBS lindelta::identify lindelta_run lindelta::sim_pinocchio
    LABELS oracle nosan)
  target_compile_definitions(test_identify_sim_pinocchio PRIVATE LINDELTA_TEST_PINOCCHIO_ENGINE)
endif()
lindelta_add_test(test_sim_plant_config
  SOURCES test_sim_plant_config.cpp
  LIBS lindelta::identify)
lindelta_add_test(test_stored_log
  SOURCES test_stored_log.cpp
  LIBS lindelta::identify)
lindelta_add_test(test_base_parameters
  SOURCES test_base_parameters.cpp
  LIBS lindelta::identify)
if(TARGET lindelta_ctrl)
  add_test(NAME identify.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_identify.sh $<TARGET_FILE:lindelta_ctrl> ${PROJECT_SOURCE_DIR})
endif()
