# A consumer with a Ruckig of its own (here: a library and headers it was
# given, OWN_RUCKIG_LIB / OWN_RUCKIG_INCLUDE) that links lindelta's trajectory
# layer too: lindelta takes the consumer's ruckig::ruckig, so the program
# links one Ruckig (no duplicate symbols).
cmake_minimum_required(VERSION 3.22)
project(lindelta_own_ruckig LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
add_library(ruckig::ruckig STATIC IMPORTED)
set_target_properties(ruckig::ruckig PROPERTIES IMPORTED_LOCATION "${OWN_RUCKIG_LIB}"
  INTERFACE_INCLUDE_DIRECTORIES "${OWN_RUCKIG_INCLUDE}")
find_package(lindelta 0.1 REQUIRED COMPONENTS trajectory)
add_executable(own_ruckig main.cpp)
target_link_libraries(own_ruckig PRIVATE ruckig::ruckig lindelta::trajectory)
