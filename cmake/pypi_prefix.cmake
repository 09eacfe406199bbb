# lindelta_pypi_prefix(OUT NAME GLOB SETUP): the install prefix of a library
# that tools/<NAME>/setup.sh installs from PyPI into <build>/<NAME>-venv.
# Taken from the cache variable LINDELTA_<NAME>_PREFIX if set (the scripts in
# tools/ pass it), else found in this build folder's venv (GLOB, relative to
# the venv, names the prefix), else — with LINDELTA_AUTO_SETUP (default ON
# for lindelta's own build, OFF when another project includes it with
# add_subdirectory: nothing runs pip behind its back) — installed now by
# running the script, so that a plain `cmake -B build` works too. OUT is
# empty if none of that gives one.
option(LINDELTA_AUTO_SETUP "Install Ruckig / TOPP-RA from PyPI into the build folder when not found" ${PROJECT_IS_TOP_LEVEL})
function(lindelta_pypi_prefix out name glob)
  string(TOUPPER ${name} upper)
  set(LINDELTA_${upper}_PREFIX "" CACHE PATH "install prefix of the pip-installed ${name} (tools/${name}/setup.sh)")
  set(prefix "${LINDELTA_${upper}_PREFIX}")
  if(NOT prefix)
    file(GLOB prefix "${CMAKE_BINARY_DIR}/${name}-venv/${glob}")
  endif()
  if(NOT prefix AND LINDELTA_AUTO_SETUP)
    message(STATUS "lindelta: ${name} not found; running tools/${name}/setup.sh ${CMAKE_BINARY_DIR}")
    execute_process(COMMAND ${PROJECT_SOURCE_DIR}/tools/${name}/setup.sh ${CMAKE_BINARY_DIR}
      OUTPUT_VARIABLE prefix OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      set(prefix "")
    endif()
  endif()
  list(LENGTH prefix n)
  if(n GREATER 1)
    list(GET prefix 0 prefix)
  endif()
  set(${out} "${prefix}" PARENT_SCOPE)
endfunction()
