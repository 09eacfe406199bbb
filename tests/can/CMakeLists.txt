lindelta_add_test(can_test
  SOURCES inproc_bus_test.cpp bus_log_test.cpp socketcan_test.cpp
  LIBS lindelta::can)
