# Identification of the dynamic parameters from run logs.
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
lindelta_add_layer(identify
  SOURCES filter.cpp bounded_lsq.cpp run_log.cpp observations.cpp base_parameters.cpp identify.cpp excitation.cpp
          write_setup.cpp validate.cpp
  DEPS lindelta::model lindelta::trajectory lindelta::control lindelta::config
  PRIVATE_DEPS fmt::fmt yaml-cpp urdfdom::urdfdom_model
  PACKAGES fmt yaml-cpp urdfdom)
