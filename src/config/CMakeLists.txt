find_package(fmt REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
lindelta_add_layer(config
  SOURCES error.cpp number_text.cpp read_text.cpp urdf_lint.cpp urdf_loader.cpp yaml_reader.cpp setup_loader.cpp controller_config.cpp
          moves_file.cpp drive_profile_reader.cpp fault_script_file.cpp setup_rules.cpp homing_reader.cpp
  DEPS lindelta::io lindelta::model lindelta::control lindelta::canopen lindelta::sim lindelta::controller
  PRIVATE_DEPS urdfdom::urdfdom_model yaml-cpp fmt::fmt
  PACKAGES urdfdom yaml-cpp fmt)
