lindelta_add_test(test_io
  SOURCES test_line_writer.cpp test_plan_full_disk.cpp test_json_escape.cpp test_file_kind.cpp test_dir_lock.cpp test_distinct_files.cpp
          test_staged_files.cpp
  LIBS lindelta::io lindelta::trajectory lindelta::config)
