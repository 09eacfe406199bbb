add_executable(stream_moves main.cpp)
target_link_libraries(stream_moves PRIVATE lindelta::lindelta)
target_compile_definitions(stream_moves PRIVATE LINDELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
