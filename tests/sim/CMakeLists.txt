file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/drive*_test.cpp)
lindelta_add_test(sim_drive_test
  SOURCES ${_sources}
  LIBS lindelta::sim)
# The drives stopping the simulated robot (config/lindelta.yaml) under gravity.
lindelta_add_test(sim_stop_test
  SOURCES stop_test.cpp
  LIBS lindelta::sim lindelta::config)
# The program's refusal of bad fault scripts (before any CAN interface is opened).
if(TARGET lindelta_simdrives)
  add_test(NAME simdrives_fault_script_errors
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/simdrives_cli_test.sh $<TARGET_FILE:lindelta_simdrives> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/simdrives-cli)
endif()
