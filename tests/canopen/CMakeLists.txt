lindelta_add_test(canopen_protocol_test
  SOURCES cia402_test.cpp interpolation_period_test.cpp sdo_client_test.cpp text_test.cpp bus_budget_test.cpp units_test.cpp
  LIBS lindelta::canopen lindelta::sim)
lindelta_add_test(canopen_master_test
  SOURCES master_test.cpp master_faults_test.cpp bring_up_errors_test.cpp bring_up_stop_test.cpp leaving_the_bus_test.cpp emcy_test.cpp
  LIBS lindelta::canopen lindelta::sim)
lindelta_add_test(canopen_homing_test
  SOURCES homing_test.cpp
  LIBS lindelta::canopen lindelta::sim)
# Counts heap allocations by replacing malloc and operator new: not with a
# sanitizer (its allocator must own malloc; even test discovery would break).
if(NOT LINDELTA_SANITIZE)
  lindelta_add_test(canopen_alloc_test
    SOURCES alloc_test.cpp
    LIBS lindelta::canopen lindelta::sim lindelta_count_allocations
    LABELS nosan)
endif()
