# The integration scenario (scenario.hpp, shared with tests/vcan/) on the
# in-process bus: master, three simulated drives and a sniffer, on every host.
lindelta_add_test(scenario_inproc_test
  SOURCES scenario_inproc_test.cpp
  LIBS lindelta::canopen lindelta::sim
  LABELS integration)
