# lindelta_ctrl as a user meets it: exit statuses, every flag against bad
# values (cli_fuzz), the plot drawn without a shell and from the installed data folder.
if(TARGET lindelta_ctrl)
  add_test(NAME cli_installed_plot
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/installed_plot.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/installed)
  set_tests_properties(cli_installed_plot PROPERTIES LABELS "cli;nosan" TIMEOUT 120)
endif()
# Every flag and positional of every subcommand (read from --help) × {missing,
# nan, inf, -1, 0, 1e308, abc, ""}: one line on stderr and a documented
# non-zero status, never a signal, a hang or a completed run (~5 s).
if(TARGET lindelta_ctrl)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME cli_fuzz
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_fuzz.py $<TARGET_FILE:lindelta_ctrl>
            --config ${PROJECT_SOURCE_DIR}/config/lindelta.yaml --jobs 2 --timeout 60
            --min-cases 430)  # 439 today: fewer means --help lost flags or was misread
  set_tests_properties(cli_fuzz PROPERTIES LABELS "cli" TIMEOUT 300)
endif()
