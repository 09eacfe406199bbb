lindelta_add_layer(model
  SOURCES robot.cpp kinematics.cpp dynamics.cpp regressor.cpp
  DEPS Eigen3::Eigen)
