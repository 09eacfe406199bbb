find_package(fmt REQUIRED)
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
lindelta_add_layer(canopen SOURCES ${_sources} DEPS lindelta::can PRIVATE_DEPS fmt::fmt PACKAGES fmt)
