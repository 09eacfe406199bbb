find_package(Threads REQUIRED)
# The integration scenario on the in-process bus: runs on every host.
lindelta_add_test(scenario_inproc_test
  SOURCES inproc_scenario_test.cpp
  LIBS lindelta::canopen lindelta::sim)
# The same scenario over a real kernel vcan0 (tools/vcan/run-tests.sh runs these).
lindelta_add_test(vcan_integration_test
  SOURCES vcan_test.cpp
  LIBS lindelta::canopen lindelta::sim Threads::Threads
  LABELS vcan)
