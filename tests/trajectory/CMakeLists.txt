lindelta_add_test(test_trajectory
  SOURCES test_path.cpp test_time_optimal.cpp test_jerk_limited.cpp
  LIBS lindelta::trajectory)
