# The Pinocchio model of the robot (oracle + benchmark peer), when Pinocchio is
# available: from LINDELTA_PINOCCHIO_PREFIX (the cmeel prefix printed by
# tools/pinocchio/setup.sh), else from <build>/pinocchio-venv, else from
# CMAKE_PREFIX_PATH. Sets LINDELTA_PINOCCHIO_FOUND / LINDELTA_PINOCCHIO_REASON
# in the including scope. Included from tests/oracle and bench/pinocchio; the
# first one defines the target.
if(TARGET lindelta_pinocchio_delta)
  set(LINDELTA_PINOCCHIO_FOUND TRUE PARENT_SCOPE)
  return()
endif()

set(LINDELTA_PINOCCHIO_PREFIX "" CACHE PATH "cmeel prefix of a pip-installed pin (tools/pinocchio/setup.sh)")
set(_prefix "${LINDELTA_PINOCCHIO_PREFIX}")
if(NOT _prefix)
  file(GLOB _prefix "${CMAKE_BINARY_DIR}/pinocchio-venv/lib/python3*/site-packages/cmeel.prefix")
endif()
# Only this directory sees the prefix: the rest of the project keeps Debian's
# Boost, urdfdom, etc.
if(_prefix)
  list(PREPEND CMAKE_PREFIX_PATH ${_prefix})
endif()
set(Boost_NO_WARN_NEW_VERSIONS ON)  # cmeel ships Boost 1.90, newer than FindBoost knows
find_package(pinocchio 4.1 CONFIG QUIET)
if(NOT pinocchio_FOUND)
  set(LINDELTA_PINOCCHIO_FOUND FALSE PARENT_SCOPE)
  if(_prefix)
    set(LINDELTA_PINOCCHIO_REASON "Pinocchio 4.1 not usable from ${_prefix}" PARENT_SCOPE)
  else()
    set(LINDELTA_PINOCCHIO_REASON "Pinocchio not found: run tools/pinocchio/setup.sh ${CMAKE_BINARY_DIR} (pip install pin==4.1.0) and reconfigure, or set LINDELTA_PINOCCHIO_PREFIX" PARENT_SCOPE)
  endif()
  message(STATUS "lindelta: Pinocchio oracle and peer benchmark disabled (Pinocchio not found)")
  return()
endif()
message(STATUS "lindelta: Pinocchio ${pinocchio_VERSION} for the oracle and the peer benchmark: ${pinocchio_DIR}")

# Shared, with Pinocchio private: consumers need neither its headers nor its
# imported targets (which are local to this directory).
add_library(lindelta_pinocchio_delta SHARED pinocchio_delta.cpp)
target_include_directories(lindelta_pinocchio_delta PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lindelta_pinocchio_delta PUBLIC lindelta::model PRIVATE pinocchio::pinocchio_default)
set_target_properties(lindelta_pinocchio_delta PROPERTIES BUILD_RPATH "${_prefix}/lib")
set(LINDELTA_PINOCCHIO_FOUND TRUE PARENT_SCOPE)
