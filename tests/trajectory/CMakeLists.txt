lindelta_add_test(test_trajectory
  SOURCES test_path.cpp test_time_optimal.cpp test_jerk_limited.cpp test_moves.cpp
  LIBS lindelta::trajectory)
