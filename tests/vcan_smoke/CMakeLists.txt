# Needs a real kernel vcan0: run by tools/vcan/run-tests.sh (natively or in a
# qemu guest), never by the host test stage (label vcan). Registered by hand
# rather than with lindelta_add_test to add RESOURCE_LOCK: every test on vcan0
# shares one bus, so ctest -j must not run two of them at once.
add_executable(vcan_smoke_test vcan_smoke_test.cpp)
target_link_libraries(vcan_smoke_test PRIVATE GTest::gtest GTest::gtest_main lindelta_warnings)
gtest_discover_tests(vcan_smoke_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS vcan RESOURCE_LOCK vcan0)
