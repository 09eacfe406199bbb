# sim.engine: pinocchio (src/sim_pinocchio) against lindelta's model, and its
# cycle allocation-free. Without Pinocchio these fail: they are required.
if(TARGET lindelta_sim_pinocchio)
  lindelta_add_test(test_pinocchio_plant
    SOURCES test_pinocchio_plant.cpp
    LIBS lindelta::sim_pinocchio lindelta_run lindelta::config
    LABELS oracle nosan)  # Pinocchio is set up for the Release build only
  if(NOT LINDELTA_SANITIZE)
    lindelta_add_test(test_pinocchio_plant_alloc
      SOURCES test_pinocchio_plant_alloc.cpp
      LIBS lindelta::sim_pinocchio lindelta_test_sim_cycle lindelta_count_allocations
      LABELS oracle nosan)
    target_compile_definitions(test_pinocchio_plant_alloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  endif()
else()
  add_test(NAME sim_pinocchio_unavailable
    COMMAND sh -c "echo 'sim.engine pinocchio is required: ${LINDELTA_SIM_PINOCCHIO_REASON}' >&2; exit 1")
  set_tests_properties(sim_pinocchio_unavailable PROPERTIES LABELS "oracle;nosan")
endif()
