# Hostile inputs against the real lindelta_ctrl (issue 18): each test gives
# the input, checks the exit status, the message and what is left on disk.
if(TARGET lindelta_ctrl)
  lindelta_add_test(test_hostile
    SOURCES test_plan_outputs.cpp test_run_outputs.cpp test_identify_outputs.cpp test_stop_signals.cpp
            test_config_cli.cpp test_bus_log_stall.cpp
    LIBS lindelta_run lindelta::io)
  target_compile_definitions(test_hostile PRIVATE LINDELTA_CTRL="$<TARGET_FILE:lindelta_ctrl>")
  add_dependencies(test_hostile lindelta_ctrl)
endif()
# GCC 12 at -O1 with the sanitizers (tools/test.sh's sanitizer build) warns
# inside libstdc++'s regex compiler (-Wmaybe-uninitialized on a std::function
# in _Compiler::_M_disjunction), not in these tests' code.
if(TARGET test_hostile AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(test_hostile PRIVATE -Wno-maybe-uninitialized)
endif()
