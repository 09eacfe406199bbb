find_package(fmt REQUIRED)
lindelta_add_layer(run
  SOURCES exit_status.cpp output_dir.cpp record.cpp torque_stats.cpp report.cpp sim_rig.cpp lifecycle.cpp
          lifecycle_report.cpp stop_request.cpp cycle.cpp run_loop.cpp background_plan.cpp sim_fault.cpp run.cpp
          move_stream.cpp bus_log_file.cpp
  DEPS lindelta::control lindelta::config lindelta::canopen lindelta::sim lindelta::rt lindelta::io
  PRIVATE_DEPS fmt::fmt)
