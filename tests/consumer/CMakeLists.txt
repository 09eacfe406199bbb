# find_package(lindelta) and add_subdirectory(lindelta) both give lindelta::lindelta.
add_test(NAME consumer_find_package_and_subdirectory
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_consumer.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work)
# The script checks each consumer's exit status and output itself: ctest goes by its status.
set_tests_properties(consumer_find_package_and_subdirectory PROPERTIES LABELS "nosan" TIMEOUT 600)
