find_package(GTest REQUIRED)
include(GoogleTest)

# lindelta_add_test(NAME SOURCES... [LIBS ...] [LABELS ...] [TIMEOUT S]): one gtest binary, registered with ctest.
function(lindelta_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main lindelta_warnings)
  target_compile_definitions(${name} PRIVATE LINDELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # gtest_discover_tests takes PROPERTIES as a flat list: escape the labels' ';'.
  string(REPLACE ";" "\\;" _labels "${T_LABELS}")
  if("vcan" IN_LIST T_LABELS)  # all vcan tests share one bus: never two at once
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${_labels}" RESOURCE_LOCK vcan0)
  elseif(T_TIMEOUT)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${_labels}" TIMEOUT ${T_TIMEOUT})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${_labels}")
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
