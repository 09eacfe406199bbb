# lindelta_ctrl as a user meets it: exit statuses, every flag against bad
# values (cli_fuzz), the plot drawn without a shell and from the installed data folder.
if(TARGET lindelta_ctrl)
  add_test(NAME cli_installed_plot
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/installed_plot.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/installed)
  set_tests_properties(cli_installed_plot PROPERTIES LABELS "cli;nosan" TIMEOUT 120)
endif()
