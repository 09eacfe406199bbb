find_package(fmt REQUIRED)
lindelta_add_layer(trajectory
  SOURCES paper_trajectory.cpp fourier_trajectory.cpp torque_sample.cpp plan.cpp payload.cpp motion.cpp
  DEPS lindelta::model lindelta::io
  PRIVATE_DEPS fmt::fmt)
