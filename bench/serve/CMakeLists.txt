# The network layer's own cost, in-process (no socket): one call through the
# dispatcher, and one publish fanned out to N clients. The loopback figures
# (latency, notifications/s, CPU) come from serve_bench.py beside this file.
if(TARGET lindelta_serve)
  find_package(nlohmann_json 3.11 REQUIRED)
  add_executable(bench_serve bench_serve.cpp)
  target_include_directories(bench_serve PRIVATE ${PROJECT_SOURCE_DIR}/src/serve)
  target_link_libraries(bench_serve PRIVATE lindelta::serve nlohmann_json::nlohmann_json benchmark::benchmark
    benchmark::benchmark_main lindelta_warnings)
endif()
