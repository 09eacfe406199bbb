# Ruckig (Community, MIT; PyPI wheel `ruckig`, tools/ruckig/setup.sh) for the
# jerk-limited profiles of the trajectory layer: lindelta_add_ruckig(TARGET).
#
# Its compiled code goes into TARGET itself: the objects of the wheel's
# libruckig.a (but its cloud client, which the Community version uses only for
# intermediate waypoints through a remote API, never here) are added to the
# target's sources, and its headers are a private include directory. So an
# installed lindelta carries Ruckig inside liblindelta_trajectory.a and a
# find_package(lindelta) consumer needs nothing more; lindelta's public
# headers never include Ruckig's.
include(${CMAKE_CURRENT_LIST_DIR}/pypi_prefix.cmake)
function(lindelta_add_ruckig target)
  lindelta_pypi_prefix(prefix ruckig "lib/python3*/site-packages")
  set(lib "${prefix}/lib64/libruckig.a")
  if(NOT prefix OR NOT EXISTS "${lib}" OR NOT EXISTS "${prefix}/include/ruckig/ruckig.hpp")
    message(FATAL_ERROR "lindelta needs Ruckig (pip install ruckig): run tools/ruckig/setup.sh ${CMAKE_BINARY_DIR} "
                        "(or tools/build.sh), or pass -DLINDELTA_RUCKIG_PREFIX=<site-packages with lib64/libruckig.a> "
                        "(looked in '${prefix}')")
  endif()
  set(dir "${CMAKE_BINARY_DIR}/ruckig-objects")
  if(NOT EXISTS "${dir}/.from" OR "${lib}" IS_NEWER_THAN "${dir}/.from")
    file(REMOVE_RECURSE "${dir}")
    file(MAKE_DIRECTORY "${dir}")
    execute_process(COMMAND ${CMAKE_AR} x "${lib}" WORKING_DIRECTORY "${dir}" RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "cannot unpack ${lib} (${CMAKE_AR} x: ${rc})")
    endif()
    file(REMOVE "${dir}/cloud_client.cpp.o")
    file(WRITE "${dir}/.from" "${lib}\n")
  endif()
  file(GLOB objects "${dir}/*.o")
  set_source_files_properties(${objects} PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
  target_sources(${target} PRIVATE ${objects})
  target_include_directories(${target} SYSTEM PRIVATE "${prefix}/include")
  message(STATUS "lindelta: Ruckig from ${prefix} (built into ${target})")
endfunction()
