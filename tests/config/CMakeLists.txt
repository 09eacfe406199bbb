lindelta_add_test(test_config
  SOURCES test_urdf.cpp test_setup.cpp test_bad_input.cpp
  LIBS lindelta::config lindelta::model lindelta::trajectory)

# The usual URDF tool accepts the shipped file (liburdfdom-tools).
find_program(LINDELTA_CHECK_URDF check_urdf)
if(LINDELTA_CHECK_URDF)
  add_test(NAME config_check_urdf COMMAND ${LINDELTA_CHECK_URDF} ${PROJECT_SOURCE_DIR}/config/lindelta.urdf)
  set_tests_properties(config_check_urdf PROPERTIES
    PASS_REGULAR_EXPRESSION "Successfully Parsed XML" FAIL_REGULAR_EXPRESSION "Error|error")
endif()
