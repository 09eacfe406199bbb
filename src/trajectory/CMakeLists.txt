lindelta_add_layer(trajectory
  SOURCES paper_trajectory.cpp torque_sample.cpp
  DEPS lindelta::model)
