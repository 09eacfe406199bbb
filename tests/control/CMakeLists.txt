lindelta_add_test(test_control
  SOURCES test_motion.cpp test_control_law.cpp
  LIBS lindelta::control)
