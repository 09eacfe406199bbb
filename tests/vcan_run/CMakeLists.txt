# `lindelta_ctrl run --bus vcan0` against `lindelta_simdrives --robot`: the same
# run as --bus sim, over a real kernel bus (tools/vcan/run-tests.sh runs it).
# Both modes. The guest runs with -icount (guest time follows its instruction
# count), so host load no longer stalls the CSP setpoints into a following
# error; the CSP run, with torque feedforward, passes there as CST does.
if(TARGET lindelta_ctrl AND TARGET lindelta_simdrives)
  foreach(mode cst csp)
    add_test(NAME vcan_lindelta_ctrl_run_${mode}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_over_vcan.sh $<TARGET_FILE:lindelta_ctrl>
              $<TARGET_FILE:lindelta_simdrives> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/out-${mode} ${mode})
    set_tests_properties(vcan_lindelta_ctrl_run_${mode} PROPERTIES LABELS vcan TIMEOUT 600 RESOURCE_LOCK vcan0)
  endforeach()
endif()
# A fault scripted into lindelta_simdrives (--faults) stops lindelta_ctrl run
# over vcan0, its report naming the node and the cause.
if(TARGET lindelta_ctrl AND TARGET lindelta_simdrives)
  foreach(fault emcy heartbeat)
    add_test(NAME vcan_fault_script_${fault}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fault_over_vcan.sh $<TARGET_FILE:lindelta_ctrl>
              $<TARGET_FILE:lindelta_simdrives> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fault-${fault} ${fault})
    set_tests_properties(vcan_fault_script_${fault} PROPERTIES LABELS vcan TIMEOUT 300 RESOURCE_LOCK vcan0)
  endforeach()
endif()
