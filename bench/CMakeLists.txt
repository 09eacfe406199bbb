# Google Benchmark suite: one binary per area (bench_<area>.cpp), all built into build/bench.
file(GLOB _benches ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${_benches})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lindelta::lindelta lindelta_test_sim_cycle benchmark::benchmark
    benchmark::benchmark_main lindelta_warnings)
endforeach()
file(GLOB _subs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(sub ${_subs})
  if(IS_DIRECTORY ${sub} AND EXISTS ${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
