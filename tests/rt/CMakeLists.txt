lindelta_add_test(test_rt_check
  SOURCES test_cyclictest_parse.cpp
  LIBS lindelta::rt)
# check-rt as a user runs it: cyclictest (rt-tests, tools/setup.sh) and the
# loop for 2 s; fails, never skips, without cyclictest.
if(TARGET lindelta_ctrl)
  lindelta_add_test(test_check_rt_cli
    SOURCES test_check_rt_cli.cpp
    LABELS cli
    TIMEOUT 60)
  target_compile_definitions(test_check_rt_cli PRIVATE LINDELTA_CTRL="$<TARGET_FILE:lindelta_ctrl>")
  target_include_directories(test_check_rt_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_dependencies(test_check_rt_cli lindelta_ctrl)
endif()
