lindelta_add_layer(io
  SOURCES line_writer.cpp spawn.cpp json_escape.cpp)
