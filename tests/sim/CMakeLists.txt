file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/drive*_test.cpp)
lindelta_add_test(sim_drive_test
  SOURCES ${_sources}
  LIBS lindelta::sim)
# The drives stopping the simulated robot (config/lindelta.yaml) under gravity.
lindelta_add_test(sim_stop_test
  SOURCES stop_test.cpp
  LIBS lindelta::sim lindelta::config)
