find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
add_executable(lindelta_ctrl main.cpp options.cpp stop_signals.cpp output_check.cpp plan_command.cpp run_command.cpp plot_command.cpp identify_command.cpp
  calibrate_command.cpp calibration_run.cpp job_options.cpp check_rt_command.cpp serve_command.cpp
  data_path.cpp)
target_link_libraries(lindelta_ctrl PRIVATE lindelta::lindelta lindelta_run lindelta_cell CLI11::CLI11 fmt::fmt lindelta_warnings)
# The plot script: tools/ of the source tree for the binary in this build tree,
# DATADIR/lindelta/ (found relative to the binary) once installed.
file(RELATIVE_PATH _data_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/lindelta)
target_compile_definitions(lindelta_ctrl PRIVATE LINDELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LINDELTA_BUILD_EXE_DIR="${CMAKE_CURRENT_BINARY_DIR}" LINDELTA_DATA_FROM_BIN="${_data_from_bin}")
install(TARGETS lindelta_ctrl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plot_torque.py ${PROJECT_SOURCE_DIR}/tools/plot_scaling.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/lindelta)
# The operator page `serve` answers on GET / (docs/serve.md).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/apps/cell/www/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lindelta/www)
# sim.engine: pinocchio when Pinocchio was found (src/sim_pinocchio); the
# installed program finds Pinocchio's libraries where the build found them.
if(TARGET lindelta_sim_pinocchio)
  target_link_libraries(lindelta_ctrl PRIVATE lindelta::sim_pinocchio)
  target_compile_definitions(lindelta_ctrl PRIVATE LINDELTA_WITH_PINOCCHIO_ENGINE)
  set_target_properties(lindelta_ctrl PROPERTIES INSTALL_RPATH "${LINDELTA_SIM_PINOCCHIO_RPATH}")
endif()
