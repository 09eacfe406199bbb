# The simulation layer: the simulated CiA 402 drive (drive.cpp and its parts) and the robot plant they move.
find_package(fmt REQUIRED)
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
lindelta_add_layer(sim SOURCES ${_sources} DEPS lindelta::can lindelta::canopen lindelta::model PRIVATE_DEPS fmt::fmt PACKAGES fmt)
