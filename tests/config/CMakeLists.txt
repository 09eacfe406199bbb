find_package(urdfdom REQUIRED)  # console_bridge, for the handler-restore test
lindelta_add_test(test_config
  SOURCES test_urdf.cpp test_setup.cpp test_bad_input.cpp test_number_text.cpp test_moves_file.cpp test_drive_limits.cpp test_fault_script.cpp test_setup_rules.cpp test_homing_config.cpp
  LIBS lindelta::config lindelta::model lindelta::trajectory lindelta_test_support urdfdom::urdfdom_model)

# The usual URDF tool accepts the shipped file (liburdfdom-tools).
find_program(LINDELTA_CHECK_URDF check_urdf)
if(LINDELTA_CHECK_URDF)
  add_test(NAME config_check_urdf COMMAND ${PROJECT_SOURCE_DIR}/tests/cli/expect_exit.sh 0 "Successfully Parsed XML"
           ${LINDELTA_CHECK_URDF} ${PROJECT_SOURCE_DIR}/config/lindelta.urdf)
  set_tests_properties(config_check_urdf PROPERTIES FAIL_REGULAR_EXPRESSION "Error|error")
endif()

# The programs turn a bad config into one message and a non-zero exit.
if(TARGET lindelta_ctrl)
  set(_bad ${CMAKE_CURRENT_SOURCE_DIR}/bad)
  foreach(case "zero_counts.yaml|counts_per_rev" "unknown_key.yaml|unknown key 'pulley_radious'"
                "malformed.yaml|malformed" "no_such_file.yaml|cannot open the file")
    string(REPLACE "|" ";" case "${case}")
    list(GET case 0 file)
    list(GET case 1 expect)
    add_test(NAME config_cli_rejects_${file}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_rejects.sh $<TARGET_FILE:lindelta_ctrl> ${_bad}/${file} "${expect}"
              plan --trajectory spiral --out ${CMAKE_CURRENT_BINARY_DIR}/never.csv)
  endforeach()
endif()
