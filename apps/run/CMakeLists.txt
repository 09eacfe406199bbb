# lindelta_ctrl's runner, out of the library: a run's loop, output folder,
# record, report, exit statuses, fault injection and signal handling around
# lindelta::controller. Built for the programs, the tests and the examples;
# never installed or exported (an embedding user links lindelta::controller).
find_package(fmt REQUIRED)
add_library(lindelta_run STATIC
  exit_status.cpp output_dir.cpp record.cpp torque_stats.cpp report.cpp lifecycle_report.cpp stop_request.cpp
  run_loop.cpp background_plan.cpp sim_fault.cpp run.cpp runner_finish.cpp run_homing.cpp homing_report.cpp bus_log_file.cpp)
target_include_directories(lindelta_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lindelta_run PUBLIC lindelta::controller lindelta::config lindelta::sim lindelta::io
  PRIVATE fmt::fmt lindelta_warnings)
