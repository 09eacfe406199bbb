# The network layer: its dispatcher and checks in-process (GoogleTest), and
# the real server driven over loopback by an independent client, Python
# `websockets` (Debian python3-websockets for /usr/bin/python3, tools/setup.sh).
if(NOT TARGET lindelta_serve)
  return()
endif()
find_package(nlohmann_json 3.11 REQUIRED)
lindelta_add_test(test_serve
  SOURCES test_serve_core.cpp test_serve_units.cpp
  LIBS lindelta::serve nlohmann_json::nlohmann_json)
target_include_directories(test_serve PRIVATE ${PROJECT_SOURCE_DIR}/src/serve)

find_package(fmt REQUIRED)
add_executable(serve_test_server serve_test_server.cpp)
target_link_libraries(serve_test_server PRIVATE lindelta::serve fmt::fmt lindelta_warnings)

set(LINDELTA_SERVE_PYTHON "/usr/bin/python3" CACHE FILEPATH "python with the websockets module (Debian python3-websockets)")
execute_process(COMMAND ${LINDELTA_SERVE_PYTHON} -c "import websockets" RESULT_VARIABLE _ws_missing OUTPUT_QUIET ERROR_QUIET)
# One ctest test per group of cases; each starts its own server.
set(_cases jsonrpc malformed_flood request_flood slow_reader events_overflow half_open connection_limit
           several_clients token control static_files shutdown)
foreach(c ${_cases})
  if(_ws_missing)
    add_test(NAME serve_client.${c}
      COMMAND sh -c "echo 'FAILED: ${LINDELTA_SERVE_PYTHON} has no websockets module: apt-get install python3-websockets (tools/setup.sh)'; exit 1")
  else()
    add_test(NAME serve_client.${c}
      COMMAND ${LINDELTA_SERVE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_serve.py --server $<TARGET_FILE:serve_test_server>
              --www ${CMAKE_CURRENT_SOURCE_DIR}/www --case ${c})
  endif()
  set_tests_properties(serve_client.${c} PROPERTIES LABELS "serve" TIMEOUT 120)
endforeach()
