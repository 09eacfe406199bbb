lindelta_add_layer(io
  SOURCES line_writer.cpp spawn.cpp json_escape.cpp file_kind.cpp dir_lock.cpp distinct_files.cpp staged_files.cpp)
