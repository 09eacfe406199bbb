lindelta_add_layer(model
  SOURCES robot.cpp kinematics.cpp dynamics.cpp regressor.cpp stage.cpp
  DEPS Eigen3::Eigen
  PACKAGES Eigen3)
