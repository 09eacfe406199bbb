# Any message a client may send, through the dispatcher and Params.
target_compile_options(lindelta_serve PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
target_link_options(lindelta_serve INTERFACE $<BUILD_INTERFACE:-fsanitize=address,undefined>)
find_package(nlohmann_json 3.11 REQUIRED)
lindelta_add_fuzzer(fuzz_serve_rpc SOURCES fuzz_serve_rpc.cpp LIBS lindelta::serve nlohmann_json::nlohmann_json
  SECONDS 20 CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
target_include_directories(fuzz_serve_rpc PRIVATE ${PROJECT_SOURCE_DIR}/src/serve)
