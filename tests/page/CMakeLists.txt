# The operator page (apps/cell/www) in a real browser: Debian's headless
# chromium and chromedriver, driven by Debian's python3-selenium for
# /usr/bin/python3, against the cell's test server. Without them the tests
# fail naming the packages (tools/setup.sh installs them).
if(NOT TARGET cell_test_server OR NOT TARGET lindelta_ctrl)
  return()
endif()
set(_py /usr/bin/python3)
execute_process(COMMAND ${_py} -c "import selenium, websockets" RESULT_VARIABLE _missing OUTPUT_QUIET ERROR_QUIET)
find_program(LINDELTA_CHROMEDRIVER chromedriver)
find_program(LINDELTA_CHROMIUM chromium)
foreach(c page latency)
  if(_missing OR NOT LINDELTA_CHROMEDRIVER OR NOT LINDELTA_CHROMIUM)
    add_test(NAME page.${c} COMMAND sh -c
      "echo 'FAILED: the page tests need chromium, chromium-driver, python3-selenium and python3-websockets (apt-get install; tools/setup.sh)'; exit 1")
  else()
    add_test(NAME page.${c}
      COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/test_page.py --server $<TARGET_FILE:cell_test_server>
              --ctrl $<TARGET_FILE:lindelta_ctrl> --source ${PROJECT_SOURCE_DIR} --case ${c}
              --shots ${CMAKE_CURRENT_BINARY_DIR}/shots)
  endif()
  # A browser and a 1 kHz controller want the two cores to themselves: run alone, Release only.
  set_tests_properties(page.${c} PROPERTIES LABELS "page;nosan" TIMEOUT 240 RUN_SERIAL TRUE)
endforeach()
