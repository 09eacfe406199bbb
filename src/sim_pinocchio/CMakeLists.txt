# sim.engine: pinocchio (lindelta/sim/pinocchio_plant.hpp): the simulated robot
# integrated by Pinocchio from the URDF. Its own library, so that the layers
# (lindelta::model, lindelta::sim, ...) and the installed package never depend
# on Pinocchio; programs that link it call use_pinocchio_engine(). Built when
# Pinocchio is found (tools/pinocchio/setup.sh); not installed.
include(${PROJECT_SOURCE_DIR}/cmake/pinocchio.cmake)
lindelta_find_pinocchio()
if(NOT LINDELTA_PINOCCHIO_FOUND)
  message(STATUS "lindelta: sim.engine pinocchio not built: ${LINDELTA_PINOCCHIO_REASON}")
  set(LINDELTA_SIM_PINOCCHIO_REASON "${LINDELTA_PINOCCHIO_REASON}" CACHE INTERNAL "")
  return()
endif()
message(STATUS "lindelta: sim.engine pinocchio with Pinocchio ${pinocchio_VERSION}: ${pinocchio_DIR}")
add_library(lindelta_sim_pinocchio STATIC pinocchio_plant.cpp)
add_library(lindelta::sim_pinocchio ALIAS lindelta_sim_pinocchio)
target_include_directories(lindelta_sim_pinocchio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lindelta_sim_pinocchio PUBLIC lindelta::sim
  PRIVATE pinocchio::pinocchio_default pinocchio::pinocchio_parsers lindelta_warnings)
# A program linking it finds Pinocchio's shared libraries in the venv.
set(LINDELTA_SIM_PINOCCHIO_RPATH "${LINDELTA_PINOCCHIO_LIBDIR}" CACHE INTERNAL "")
