# TOPP-RA (cmeel-toppra from PyPI, tools/toppra/setup.sh) behind a small shared
# library: the independent time-optimal scaling for the tests and the motion
# benchmark. Sets LINDELTA_TOPPRA_FOUND / LINDELTA_TOPPRA_REASON in the
# including scope; included from tests/toppra and bench/motion, the first
# defines the target.
if(TARGET lindelta_toppra_peer)
  set(LINDELTA_TOPPRA_FOUND TRUE PARENT_SCOPE)
  return()
endif()
include(${PROJECT_SOURCE_DIR}/cmake/pypi_prefix.cmake)
lindelta_pypi_prefix(_prefix toppra "lib/python3*/site-packages/cmeel.prefix")
if(_prefix)
  list(PREPEND CMAKE_PREFIX_PATH ${_prefix})  # this directory only
endif()
find_package(toppra CONFIG QUIET)
if(NOT toppra_FOUND)
  set(LINDELTA_TOPPRA_FOUND FALSE PARENT_SCOPE)
  set(LINDELTA_TOPPRA_REASON "TOPP-RA not found (prefix '${_prefix}'): run tools/toppra/setup.sh ${CMAKE_BINARY_DIR} (pip install cmeel-toppra) and reconfigure, or set LINDELTA_TOPPRA_PREFIX" PARENT_SCOPE)
  message(STATUS "lindelta: TOPP-RA not found: its comparison test will FAIL")
  return()
endif()
message(STATUS "lindelta: TOPP-RA ${toppra_VERSION} for the time-scaling comparison: ${toppra_DIR}")
add_library(lindelta_toppra_peer SHARED toppra_peer.cpp)
target_include_directories(lindelta_toppra_peer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# TOPP-RA public: a program that also links Ruckig's objects (built by GCC 13,
# they name std::ios_base_library_init, which libtoppra.so exports and Debian's
# libstdc++ has not) must have libtoppra.so on its own link line.
target_link_libraries(lindelta_toppra_peer PUBLIC lindelta::trajectory toppra::toppra PRIVATE lindelta_warnings)
set_target_properties(lindelta_toppra_peer PROPERTIES BUILD_RPATH "${_prefix}/lib")
set(LINDELTA_TOPPRA_FOUND TRUE PARENT_SCOPE)
