lindelta_add_test(test_config
  SOURCES test_urdf.cpp test_setup.cpp test_bad_input.cpp
  LIBS lindelta::config lindelta::model lindelta::trajectory)
