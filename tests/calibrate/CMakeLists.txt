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
