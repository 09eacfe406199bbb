find_package(fmt REQUIRED)
lindelta_add_layer(control
  SOURCES control_law.cpp velocity_estimator.cpp motion_check.cpp gains.cpp following_error.cpp
  DEPS lindelta::model lindelta::trajectory
  PRIVATE_DEPS fmt::fmt
  PACKAGES fmt)
