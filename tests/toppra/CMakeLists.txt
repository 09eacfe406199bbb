# lindelta's time-optimal scaling against TOPP-RA on the same paths and limits.
# TOPP-RA is required: without it a test that fails stands in its place.
add_subdirectory(peer ${CMAKE_CURRENT_BINARY_DIR}/peer)
if(LINDELTA_TOPPRA_FOUND)
  lindelta_add_test(test_toppra
    SOURCES test_toppra.cpp
    LIBS lindelta::trajectory lindelta_toppra_peer
    LABELS toppra)
else()
  add_test(NAME toppra.unavailable COMMAND sh -c "echo 'FAILED (TOPP-RA is required): ${LINDELTA_TOPPRA_REASON}'; exit 1")
  set_tests_properties(toppra.unavailable PROPERTIES LABELS "toppra")
endif()
