find_package(fmt REQUIRED)
lindelta_add_layer(trajectory
  SOURCES paper_trajectory.cpp fourier_trajectory.cpp torque_sample.cpp plan.cpp motion.cpp
  DEPS lindelta::model
  PRIVATE_DEPS fmt::fmt)
