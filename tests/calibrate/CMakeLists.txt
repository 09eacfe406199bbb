find_package(fmt REQUIRED)
lindelta_add_test(test_calibrate
  SOURCES test_calibrate.cpp
  LIBS lindelta::calibrate fmt::fmt)
lindelta_add_test(test_calibrate_error_model
  SOURCES test_error_model.cpp
  LIBS lindelta::calibrate fmt::fmt)
