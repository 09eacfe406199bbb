# lindelta's CANopen master and simulated drive against an independent
# implementation, python-canopen (PyPI, tools/canopen/setup.sh into
# <build>/canopen-venv), on a real kernel vcan0: labelled vcan, so
# tools/vcan/run-tests.sh runs them (in the qemu guest where the kernel has no CAN).
# Without python-canopen the tests are still registered and fail, naming why.
set(LINDELTA_CANOPEN_PYTHON "" CACHE FILEPATH "python of the venv with python-canopen (tools/canopen/setup.sh prints it)")
set(_py "${LINDELTA_CANOPEN_PYTHON}")
if(NOT _py AND EXISTS "${CMAKE_BINARY_DIR}/canopen-venv/bin/python")
  set(_py "${CMAKE_BINARY_DIR}/canopen-venv/bin/python")
endif()
if(NOT _py AND LINDELTA_AUTO_SETUP)
  message(STATUS "lindelta: python-canopen not found; running tools/canopen/setup.sh ${CMAKE_BINARY_DIR}")
  execute_process(COMMAND ${PROJECT_SOURCE_DIR}/tools/canopen/setup.sh ${CMAKE_BINARY_DIR}
    OUTPUT_VARIABLE _py OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    set(_py "")
  endif()
endif()

set(_dir ${CMAKE_CURRENT_SOURCE_DIR})
if(NOT _py)
  foreach(t canopen_master_vs_simdrives canopen_homing_vs_simdrives lindelta_master_vs_canopen)
    add_test(NAME interop.${t} COMMAND sh -c "echo 'FAILED: python-canopen is required (tools/canopen/setup.sh ${CMAKE_BINARY_DIR} failed)'; exit 1")
    set_tests_properties(interop.${t} PROPERTIES LABELS "vcan;interop")
  endforeach()
  return()
endif()
message(STATUS "lindelta: python-canopen in ${_py} (interop tests)")

if(TARGET lindelta_simdrives)
  add_test(NAME interop.canopen_master_vs_simdrives
    COMMAND ${_py} ${_dir}/canopen_master_vs_simdrives.py --simdrives $<TARGET_FILE:lindelta_simdrives>
            --config ${PROJECT_SOURCE_DIR}/config/lindelta.yaml --interface vcan0)
  set_tests_properties(interop.canopen_master_vs_simdrives PROPERTIES LABELS "vcan;interop" RESOURCE_LOCK vcan0 TIMEOUT 300)
  # python-canopen's BaseNode402.homing() homes the simulated drives, method by method.
  add_test(NAME interop.canopen_homing_vs_simdrives
    COMMAND ${_py} ${_dir}/canopen_homing_vs_simdrives.py --simdrives $<TARGET_FILE:lindelta_simdrives>
            --config ${PROJECT_SOURCE_DIR}/config/lindelta.yaml --interface vcan0)
  set_tests_properties(interop.canopen_homing_vs_simdrives PROPERTIES LABELS "vcan;interop" RESOURCE_LOCK vcan0 TIMEOUT 300)
endif()

# lindelta's master (its SDO client, NMT) against a python-canopen LocalNode.
if(TARGET lindelta_canopen)
  lindelta_add_test(lindelta_master_vs_canopen
    SOURCES lindelta_master_vs_canopen.cpp
    LIBS lindelta::canopen
    LABELS vcan interop)
  target_compile_definitions(lindelta_master_vs_canopen PRIVATE LINDELTA_CANOPEN_PYTHON="${_py}")
endif()
