# lindelta's time-optimal scaling against TOPP-RA on the same paths and limits.
# TOPP-RA is required: without it a test that fails stands in its place.
add_subdirectory(peer ${CMAKE_CURRENT_BINARY_DIR}/peer)
if(LINDELTA_TOPPRA_FOUND)
  # Not in the sanitizer stage: libtoppra.so is the wheel's prebuilt,
  # uninstrumented library, and under ASan it frees with plain free() the
  # Eigen vectors our instrumented code allocated (Eigen's aligned allocator
  # differs between the two builds), which ASan rightly reports.
  lindelta_add_test(test_toppra
    SOURCES test_toppra.cpp
    LIBS lindelta::trajectory lindelta_toppra_peer
    LABELS toppra nosan)
else()
  add_test(NAME toppra.unavailable COMMAND sh -c "echo 'FAILED (TOPP-RA is required): ${LINDELTA_TOPPRA_REASON}'; exit 1")
  set_tests_properties(toppra.unavailable PROPERTIES LABELS "toppra")
endif()
