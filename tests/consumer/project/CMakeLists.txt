# A project outside lindelta that uses it, either installed (find_package)
# or as a subdirectory (LINDELTA_SOURCE set).
cmake_minimum_required(VERSION 3.22)
project(lindelta_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
if(LINDELTA_SOURCE)
  add_subdirectory(${LINDELTA_SOURCE} lindelta EXCLUDE_FROM_ALL)
else()
  find_package(lindelta 0.1 REQUIRED)
endif()
add_executable(consumer main.cpp)
if(LINDELTA_SOURCE)
  # One layer, as a user linking only what they use: it must bring its own
  # dependencies (model, io; Ruckig is the consumer's), and only those get built.
  target_link_libraries(consumer PRIVATE lindelta::trajectory)
else()
  target_link_libraries(consumer PRIVATE lindelta::lindelta)
endif()
