lindelta_add_layer(trajectory
  SOURCES paper_trajectory.cpp
  DEPS lindelta::model)
