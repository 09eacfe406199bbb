# Ruckig (Community, MIT) for the trajectory layer's jerk-limited profiles,
# linked as its own imported target ruckig::ruckig — never copied into a
# lindelta library, so a project that links lindelta and a Ruckig of its own
# links one Ruckig.
#
# Which Ruckig: the including project's own (a target ruckig::ruckig made
# before lindelta, or -Druckig_DIR=<its cmake folder>), else the PyPI wheel
# tools/ruckig/setup.sh installs into the build folder (LINDELTA_RUCKIG_PREFIX,
# or — only with LINDELTA_AUTO_SETUP — installed at configure time). Of the
# wheel's libruckig.a the cloud client is left out: it serves intermediate
# waypoints through a remote API (never used here) and was built with a newer
# libstdc++ than Debian 12's.
include(${CMAKE_CURRENT_LIST_DIR}/pypi_prefix.cmake)
set(LINDELTA_RUCKIG_FROM_WHEEL "" CACHE INTERNAL "")
if(NOT TARGET ruckig::ruckig AND ruckig_DIR)
  find_package(ruckig 0.9 CONFIG REQUIRED)
endif()
if(NOT TARGET ruckig::ruckig)
  lindelta_pypi_prefix(_prefix ruckig "lib/python3*/site-packages")
  set(_lib "${_prefix}/lib64/libruckig.a")
  if(NOT _prefix OR NOT EXISTS "${_lib}" OR NOT EXISTS "${_prefix}/include/ruckig/ruckig.hpp")
    message(FATAL_ERROR "lindelta needs Ruckig (pip install ruckig): run tools/ruckig/setup.sh ${CMAKE_BINARY_DIR} "
                        "(or tools/build.sh), pass -DLINDELTA_RUCKIG_PREFIX=<site-packages with lib64/libruckig.a>, "
                        "-Druckig_DIR=<a Ruckig's cmake folder>, or -DLINDELTA_AUTO_SETUP=ON (looked in '${_prefix}')")
  endif()
  set(_dir "${CMAKE_BINARY_DIR}/ruckig")
  if(NOT EXISTS "${_dir}/libruckig.a" OR "${_lib}" IS_NEWER_THAN "${_dir}/libruckig.a")
    file(MAKE_DIRECTORY "${_dir}")
    file(COPY_FILE "${_lib}" "${_dir}/libruckig.a")
    execute_process(COMMAND ${CMAKE_AR} d "${_dir}/libruckig.a" cloud_client.cpp.o RESULT_VARIABLE _rc)
    if(NOT _rc EQUAL 0)
      message(FATAL_ERROR "cannot take the cloud client out of ${_dir}/libruckig.a (${CMAKE_AR} d: ${_rc})")
    endif()
  endif()
  add_library(ruckig::ruckig STATIC IMPORTED GLOBAL)
  set_target_properties(ruckig::ruckig PROPERTIES IMPORTED_LOCATION "${_dir}/libruckig.a"
    INTERFACE_INCLUDE_DIRECTORIES "${_prefix}/include" INTERFACE_COMPILE_FEATURES cxx_std_20)
  set(LINDELTA_RUCKIG_FROM_WHEEL "${_prefix}" CACHE INTERNAL "")
  message(STATUS "lindelta: Ruckig from ${_prefix} (without its cloud client)")
else()
  message(STATUS "lindelta: the including project's Ruckig (ruckig::ruckig)")
endif()

# Installed beside lindelta (LIBDIR/lindelta/ruckig) when it is the wheel's,
# so that an installed lindelta finds one without the build folder; a
# consumer's own Ruckig (a ruckig::ruckig target, or ruckig_DIR) comes first.
function(lindelta_install_ruckig)
  if(NOT LINDELTA_RUCKIG_FROM_WHEEL)
    return()  # the including project's own Ruckig: its to install
  endif()
  set(dest ${CMAKE_INSTALL_LIBDIR}/lindelta/ruckig)
  install(DIRECTORY "${LINDELTA_RUCKIG_FROM_WHEEL}/include/ruckig" DESTINATION ${dest}/include
          PATTERN third_party EXCLUDE)
  install(FILES "${CMAKE_BINARY_DIR}/ruckig/libruckig.a" DESTINATION ${dest}/lib)
  install(FILES "${PROJECT_SOURCE_DIR}/cmake/ruckig-config.cmake" DESTINATION ${dest}/lib/cmake/ruckig)
endfunction()
