lindelta_add_test(test_io
  SOURCES test_line_writer.cpp test_plan_full_disk.cpp test_json_escape.cpp
  LIBS lindelta::io lindelta::trajectory lindelta::config)
