lindelta_add_test(test_trajectory
  SOURCES test_path.cpp test_time_optimal.cpp test_jerk_limited.cpp test_moves.cpp test_kinematic_limits.cpp
          test_repeated_cycle.cpp
  LIBS lindelta::trajectory lindelta::control)

# lindelta_ctrl plan with the user's jobs: what it prints and its exit status,
# both checked (tests/cli/expect_exit.sh STATUS REGEX COMMAND...).
if(TARGET lindelta_ctrl)
  set(_expect ${PROJECT_SOURCE_DIR}/tests/cli/expect_exit.sh)
  set(_ctrl $<TARGET_FILE:lindelta_ctrl> --config ${PROJECT_SOURCE_DIR}/config/lindelta.yaml)
  add_test(NAME cli_plan_pick_place COMMAND ${_expect} 0
           "2 cycles of 0\\.5[0-9]+ s: 11[0-9]\\.[0-9] cycles/min.*governing limit"
           ${_ctrl} plan --pick-place --pick=-0.1525,0,-0.98 --place=0.1525,0,-0.98
           --payload 0.1 --cycles 2 --out ${CMAKE_CURRENT_BINARY_DIR}/cli-pp.csv)
  add_test(NAME cli_plan_moves_example COMMAND ${_expect} 0 "jerk-limited, 18 moves.*duration"
           ${_ctrl} plan --moves ${PROJECT_SOURCE_DIR}/examples/moves/tray.yaml
           --profile jerk-limited --out ${CMAKE_CURRENT_BINARY_DIR}/cli-tray.csv)
  # A bad key is a config error (3), an unreachable move a refusal (5).
  add_test(NAME cli_plan_moves_bad_key COMMAND ${_expect} 3 "bad_moves\\.yaml:5: moves\\[1\\]\\.blnd: unknown key"
           ${_ctrl} plan --moves ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_moves.yaml
           --out ${CMAKE_CURRENT_BINARY_DIR}/cli-bad.csv)
  add_test(NAME cli_plan_moves_unreachable COMMAND ${_expect} 5 "move 2 \\(line 5, to \\[0\\.9, 0, -0\\.95\\]\\): at \\("
           ${_ctrl} plan --moves ${CMAKE_CURRENT_SOURCE_DIR}/cli/unreachable.yaml
           --out ${CMAKE_CURRENT_BINARY_DIR}/cli-unreachable.csv)
  set_tests_properties(cli_plan_pick_place cli_plan_moves_example cli_plan_moves_bad_key cli_plan_moves_unreachable
    PROPERTIES LABELS cli)
endif()

# Jobs that were refused and must plan (issue 18): stacking on one spot (a
# vertical pick-and-place), and a jerk limit far below the default. Exit 0
# required (no PASS_REGULAR_EXPRESSION: ctest checks the status).
if(TARGET lindelta_ctrl)
  add_test(NAME cli_plan_stacking COMMAND ${_ctrl} plan --pick-place --pick=0,0,-0.98 --place=0,0,-1.0
           --cycles 3 --out ${CMAKE_CURRENT_BINARY_DIR}/cli-stack.csv)
  add_test(NAME cli_plan_low_jerk COMMAND ${_ctrl} plan --pick-place --pick=-0.1525,0,-0.98 --place=0.1525,0,-0.98
           --profile jerk-limited --jerk 20 --out ${CMAKE_CURRENT_BINARY_DIR}/cli-low-jerk.csv)
endif()
