# The simulation layer: simulated CiA 402 drives (drive*.cpp) and, later, the robot plant.
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
lindelta_add_layer(sim SOURCES ${_sources} DEPS lindelta::can lindelta::canopen lindelta::model)
