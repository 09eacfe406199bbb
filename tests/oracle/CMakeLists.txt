# lindelta against Pinocchio on the same robot (issue 6). Without Pinocchio the
# test is still registered and reports SKIPPED with the reason.
add_subdirectory(pinocchio ${CMAKE_CURRENT_BINARY_DIR}/pinocchio)
if(LINDELTA_PINOCCHIO_FOUND)
  lindelta_add_test(test_oracle_pinocchio
    SOURCES test_oracle_pinocchio.cpp
    LIBS lindelta::model lindelta::trajectory lindelta_test_support lindelta_pinocchio_delta
    LABELS oracle)  # Pinocchio is only set up for the Release build
else()
  add_test(NAME oracle.pinocchio_unavailable
    COMMAND sh -c "echo 'SKIPPED: ${LINDELTA_PINOCCHIO_REASON}'; exit 77")
  set_tests_properties(oracle.pinocchio_unavailable PROPERTIES SKIP_RETURN_CODE 77 LABELS "oracle;nosan")
endif()
