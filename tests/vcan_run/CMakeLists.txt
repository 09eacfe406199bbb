# `lindelta_ctrl run --bus vcan0` against `lindelta_simdrives --robot`: the same
# run as --bus sim, over a real kernel bus (tools/vcan/run-tests.sh runs it).
# CST only: under qemu TCG the guest stalls for tens of ms, and a CSP drive
# rightly reports a following error when its setpoints stop that long (the
# CSP PDO exchange over vcan0 is covered by Vcan.Csp1000Cycles).
if(TARGET lindelta_ctrl AND TARGET lindelta_simdrives)
  foreach(mode cst)
    add_test(NAME vcan_lindelta_ctrl_run_${mode}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_over_vcan.sh $<TARGET_FILE:lindelta_ctrl>
              $<TARGET_FILE:lindelta_simdrives> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/out-${mode} ${mode})
    set_tests_properties(vcan_lindelta_ctrl_run_${mode} PROPERTIES LABELS vcan TIMEOUT 600 RESOURCE_LOCK vcan0)
  endforeach()
endif()
