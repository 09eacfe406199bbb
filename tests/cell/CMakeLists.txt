# lindelta_ctrl serve's resident controller (apps/cell): the target's warp,
# stop and jog in-process (GoogleTest), and the whole cell over loopback driven
# by an independent client (Python websockets), one ctest test per group.
if(NOT TARGET lindelta_cell)
  return()
endif()
lindelta_add_test(test_cell_target
  SOURCES test_warp.cpp test_cell_target.cpp test_cell_config.cpp
  LIBS lindelta_cell lindelta::trajectory lindelta_test_support)
target_include_directories(test_cell_target PRIVATE ${PROJECT_SOURCE_DIR}/apps/cell/src)

add_executable(cell_test_server cell_test_server.cpp)
target_link_libraries(cell_test_server PRIVATE lindelta_cell lindelta::config lindelta_warnings)
target_compile_definitions(cell_test_server PRIVATE LINDELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET lindelta_count_allocations)
  target_link_libraries(cell_test_server PRIVATE lindelta_count_allocations)
  target_compile_definitions(cell_test_server PRIVATE LINDELTA_COUNT_ALLOCATIONS=1)
endif()

set(_py ${LINDELTA_SERVE_PYTHON})
if(NOT _py)
  set(_py /usr/bin/python3)
endif()
execute_process(COMMAND ${_py} -c "import websockets" RESULT_VARIABLE _ws_missing OUTPUT_QUIET ERROR_QUIET)
set(_cases program must_show hostile contention faults signal homing soak)
if(TARGET lindelta_count_allocations)
  list(APPEND _cases allocations)  # the counting allocator cannot run under the sanitizers
endif()
foreach(c ${_cases})
  if(_ws_missing)
    add_test(NAME cell_client.${c}
      COMMAND sh -c "echo 'FAILED: ${_py} has no websockets module: apt-get install python3-websockets (tools/setup.sh)'; exit 1")
  else()
    add_test(NAME cell_client.${c}
      COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/test_cell.py --server $<TARGET_FILE:cell_test_server>
              --ctrl $<TARGET_FILE:lindelta_ctrl> --source ${PROJECT_SOURCE_DIR} --case ${c})
  endif()
  if(c STREQUAL "soak" OR c STREQUAL "allocations")
    set_tests_properties(cell_client.${c} PROPERTIES LABELS "serve;cell;nosan" TIMEOUT 180)
  else()
    set_tests_properties(cell_client.${c} PROPERTIES LABELS "serve;cell" TIMEOUT 180)
  endif()
  if(c STREQUAL "program")  # binds the default 127.0.0.1:7470
    set_tests_properties(cell_client.${c} PROPERTIES RESOURCE_LOCK tcp7470)
  endif()
endforeach()
