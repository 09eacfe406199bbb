find_package(GTest REQUIRED)
include(GoogleTest)

# lindelta_add_test(NAME SOURCES... [LIBS ...] [LABELS ...] [TIMEOUT S] [ONE_PROCESS]): one gtest binary,
# registered with ctest: each of its tests on its own, or with ONE_PROCESS the
# whole binary as one ctest test, for tests that share a costly fixture (a
# long simulation built once per process).
function(lindelta_add_test name)
  cmake_parse_arguments(T "ONE_PROCESS" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main lindelta_warnings)
  target_compile_definitions(${name} PRIVATE LINDELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(T_ONE_PROCESS)
    if(NOT T_TIMEOUT)
      set(T_TIMEOUT 600)
    endif()
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT})
    return()
  endif()
  # gtest_discover_tests (CMake 3.25) writes PROPERTIES unquoted into the test
  # file, so of several labels only the first survived ("LABELS soak nosan"
  # made nosan a property name, and the soak test ran under the sanitizers).
  # The labels go into an include file ctest reads after the discovered tests.
  set(_props)
  if("vcan" IN_LIST T_LABELS)  # all vcan tests share one bus: never two at once
    list(APPEND _props RESOURCE_LOCK vcan0)
  endif()
  if(T_TIMEOUT)
    list(APPEND _props TIMEOUT ${T_TIMEOUT})
  endif()
  if(_props)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${_props})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
  if(T_LABELS)
    set(_inc "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
    file(WRITE "${_inc}" "foreach(_t IN LISTS ${name}_TESTS)\n  set_tests_properties(\"\${_t}\" PROPERTIES LABELS \"${T_LABELS}\")\nendforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${_inc}")
  endif()
endfunction()

# Each folder under tests/ that has a CMakeLists.txt is one area's tests
# (support/ is the library they share, added from the top level).
file(GLOB _areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${_areas})
  if(IS_DIRECTORY ${area} AND EXISTS ${area}/CMakeLists.txt AND NOT area MATCHES "/support$")
    add_subdirectory(${area})
  endif()
endforeach()
