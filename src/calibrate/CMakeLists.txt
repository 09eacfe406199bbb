# Geometric calibration: the machine's geometry as built, fitted from measured platform positions.
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
lindelta_add_layer(calibrate
  SOURCES csv.cpp measurements.cpp geometry.cpp frame.cpp error_model.cpp identifiability.cpp poses.cpp solve.cpp
          calibrate.cpp validate.cpp write_calibration.cpp calibration_trajectory.cpp holds.cpp
  DEPS lindelta::model lindelta::trajectory lindelta::control lindelta::config lindelta::identify lindelta::sim
  PRIVATE_DEPS fmt::fmt yaml-cpp urdfdom::urdfdom_model)
