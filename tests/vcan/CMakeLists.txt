find_package(Threads REQUIRED)
# The integration scenario (tests/scenario/) over a real kernel vcan0
# (tools/vcan/run-tests.sh runs these).
lindelta_add_test(vcan_integration_test
  SOURCES vcan_test.cpp
  LIBS lindelta::canopen lindelta::sim Threads::Threads
  LABELS vcan)
# The lindelta_simdrives program on vcan0 against the master.
if(TARGET lindelta_simdrives AND TARGET lindelta_config)
  lindelta_add_test(vcan_simdrives_test
    SOURCES simdrives_program_test.cpp
    LIBS lindelta::canopen lindelta::config
    LABELS vcan)
  target_compile_definitions(vcan_simdrives_test PRIVATE
    LINDELTA_SIMDRIVES="$<TARGET_FILE:lindelta_simdrives>" LINDELTA_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(vcan_simdrives_test lindelta_simdrives)
endif()
