# A consumer that wants only the model: find_package(lindelta COMPONENTS model)
# must find Eigen and nothing else, and its link line has no fmt, urdfdom or
# yaml-cpp (check_consumer.sh looks).
cmake_minimum_required(VERSION 3.22)
project(lindelta_model_only LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(lindelta 0.1 REQUIRED COMPONENTS model)
if(TARGET lindelta::trajectory OR TARGET lindelta::config)
  message(FATAL_ERROR "COMPONENTS model loaded other components")
endif()
add_executable(model_only main.cpp)
target_link_libraries(model_only PRIVATE lindelta::model)
