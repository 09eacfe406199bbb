find_package(Threads REQUIRED)
add_executable(lindelta_simdrives main.cpp)
target_link_libraries(lindelta_simdrives PRIVATE lindelta::sim lindelta::config Threads::Threads lindelta_warnings)
install(TARGETS lindelta_simdrives RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# sim.engine: pinocchio when Pinocchio was found (src/sim_pinocchio); the
# installed program finds Pinocchio's libraries where the build found them.
if(TARGET lindelta_sim_pinocchio)
  target_link_libraries(lindelta_simdrives PRIVATE lindelta::sim_pinocchio)
  target_compile_definitions(lindelta_simdrives PRIVATE LINDELTA_WITH_PINOCCHIO_ENGINE)
  set_target_properties(lindelta_simdrives PROPERTIES INSTALL_RPATH "${LINDELTA_SIM_PINOCCHIO_RPATH}")
endif()
