add_executable(embed main.cpp)
target_link_libraries(embed PRIVATE lindelta::lindelta)
target_compile_definitions(embed PRIVATE LINDELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
