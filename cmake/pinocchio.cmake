# lindelta_find_pinocchio(): Pinocchio 4.1 from LINDELTA_PINOCCHIO_PREFIX (the
# cmeel prefix tools/pinocchio/setup.sh prints), else <build>/pinocchio-venv,
# else CMAKE_PREFIX_PATH, found in the calling directory only (the rest of the
# project keeps Debian's Boost, urdfdom, ...). Sets, in the caller's scope,
# LINDELTA_PINOCCHIO_FOUND, LINDELTA_PINOCCHIO_REASON and LINDELTA_PINOCCHIO_LIBDIR.
macro(lindelta_find_pinocchio)
  set(LINDELTA_PINOCCHIO_PREFIX "" CACHE PATH "cmeel prefix of a pip-installed pin (tools/pinocchio/setup.sh)")
  set(_lp_prefix "${LINDELTA_PINOCCHIO_PREFIX}")
  if(NOT _lp_prefix)
    file(GLOB _lp_prefix "${CMAKE_BINARY_DIR}/pinocchio-venv/lib/python3*/site-packages/cmeel.prefix")
  endif()
  if(_lp_prefix)
    list(PREPEND CMAKE_PREFIX_PATH ${_lp_prefix})
    # Pinocchio's URDF parser links the urdfdom it was built with (the wheel's),
    # not the Debian one the config layer found.
    if(EXISTS "${_lp_prefix}/lib/urdfdom/cmake/urdfdom-config.cmake")
      set(urdfdom_DIR "${_lp_prefix}/lib/urdfdom/cmake")
    endif()
  endif()
  set(Boost_NO_WARN_NEW_VERSIONS ON)  # cmeel ships Boost 1.90, newer than FindBoost knows
  find_package(pinocchio 4.1 CONFIG QUIET)
  set(LINDELTA_PINOCCHIO_FOUND ${pinocchio_FOUND})
  set(LINDELTA_PINOCCHIO_LIBDIR "${_lp_prefix}/lib")
  if(NOT pinocchio_FOUND)
    if(_lp_prefix)
      set(LINDELTA_PINOCCHIO_REASON "Pinocchio 4.1 not usable from ${_lp_prefix}")
    else()
      set(LINDELTA_PINOCCHIO_REASON "Pinocchio not found: run tools/pinocchio/setup.sh ${CMAKE_BINARY_DIR} (pip install pin==4.1.0) and reconfigure, or set LINDELTA_PINOCCHIO_PREFIX")
    endif()
  endif()
endmacro()
