find_package(fmt REQUIRED)
lindelta_add_layer(run
  SOURCES exit_status.cpp output_dir.cpp record.cpp torque_stats.cpp report.cpp sim_rig.cpp cycle.cpp run.cpp
          move_stream.cpp
  DEPS lindelta::control lindelta::config lindelta::canopen lindelta::sim lindelta::rt
  PRIVATE_DEPS fmt::fmt)
