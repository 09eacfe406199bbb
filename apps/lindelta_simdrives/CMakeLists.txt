find_package(Threads REQUIRED)
add_executable(lindelta_simdrives main.cpp)
target_link_libraries(lindelta_simdrives PRIVATE lindelta::sim lindelta::config Threads::Threads lindelta_warnings)
install(TARGETS lindelta_simdrives RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
