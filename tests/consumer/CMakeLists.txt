# The installed package and add_subdirectory, used the ways a user would
# (check_consumer.sh): its exit status is the test's.
add_test(NAME consumer_find_package_and_subdirectory
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_consumer.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(consumer_find_package_and_subdirectory PROPERTIES LABELS "nosan" TIMEOUT 900)
