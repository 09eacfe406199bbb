cmake_minimum_required(VERSION 3.22)
project(lindelta VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(LINDELTA_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(LINDELTA_BUILD_BENCH "Build the Google Benchmark suite" ${PROJECT_IS_TOP_LEVEL})
option(LINDELTA_BUILD_APPS "Build lindelta_ctrl and helper programs" ${PROJECT_IS_TOP_LEVEL})
option(LINDELTA_BUILD_EXAMPLES "Build the programs in examples/" ${PROJECT_IS_TOP_LEVEL})
option(LINDELTA_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(LINDELTA_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(LINDELTA_WERROR "Warnings are errors (CI: tools/test.sh turns it on)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Warnings apply to our own targets only: linked as $<BUILD_INTERFACE:...>, never
# installed or exported, so consumers of the package do not inherit them.
add_library(lindelta_warnings INTERFACE)
target_compile_options(lindelta_warnings INTERFACE
  $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic>
  $<$<BOOL:${LINDELTA_WERROR}>:$<BUILD_INTERFACE:-Werror>>)
if(LINDELTA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
set(LINDELTA_COMPONENTS "" CACHE INTERNAL "")
# lindelta_add_layer(NAME SOURCES... [DEPS ...] [PRIVATE_DEPS ...] [PACKAGES ...]):
# one static library per layer (the list below), lindelta::NAME, installed
# as its own find_package component. DEPS are public (lindelta layers,
# Eigen, Threads), PRIVATE_DEPS stay out of the headers; PACKAGES are the
# find_package names a consumer of the installed component needs (a static
# library's private dependencies are still linked by whoever links it).
function(lindelta_add_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;DEPS;PRIVATE_DEPS;PACKAGES" ${ARGN})
  add_library(lindelta_${name} STATIC ${L_SOURCES})
  add_library(lindelta::${name} ALIAS lindelta_${name})
  target_include_directories(lindelta_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(lindelta_${name} PUBLIC ${L_DEPS} PRIVATE ${L_PRIVATE_DEPS} $<BUILD_INTERFACE:lindelta_warnings>)
  set_target_properties(lindelta_${name} PROPERTIES EXPORT_NAME ${name})
  set(components)
  foreach(d ${L_DEPS})
    if(d MATCHES "^lindelta::(.+)$")
      list(APPEND components ${CMAKE_MATCH_1})
    endif()
  endforeach()
  set(LINDELTA_COMPONENTS ${LINDELTA_COMPONENTS} ${name} CACHE INTERNAL "")
  set(LINDELTA_${name}_COMPONENTS "${components}" CACHE INTERNAL "")
  set(LINDELTA_${name}_PACKAGES "${L_PACKAGES}" CACHE INTERNAL "")
  install(TARGETS lindelta_${name} EXPORT lindelta-${name}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT lindelta-${name} NAMESPACE lindelta:: FILE lindelta-${name}-targets.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lindelta)
endfunction()

# Ruckig (the trajectory layer's jerk-limited profiles) as its own imported
# target, found before the layers so that every directory sees it.
include(${PROJECT_SOURCE_DIR}/cmake/ruckig.cmake)

# Layers, in dependency order; a layer's folder holds its own CMakeLists.txt.
foreach(layer io model trajectory control can canopen sim rt controller config identify calibrate serve)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${layer}/CMakeLists.txt)
    add_subdirectory(src/${layer})
  endif()
endforeach()

# sim.engine: pinocchio, in a library of its own (not a layer: never exported).
add_subdirectory(src/sim_pinocchio)

# The umbrella target: every layer.
add_library(lindelta INTERFACE)
add_library(lindelta::lindelta ALIAS lindelta)
foreach(c ${LINDELTA_COMPONENTS})
  target_link_libraries(lindelta INTERFACE lindelta_${c})
endforeach()

# The runner of lindelta_ctrl (app-only: not installed, not exported).
if(LINDELTA_BUILD_APPS OR LINDELTA_BUILD_TESTS OR LINDELTA_BUILD_BENCH OR LINDELTA_BUILD_EXAMPLES)
  add_subdirectory(apps/run)
  if(TARGET lindelta_serve)
    add_subdirectory(apps/cell)  # lindelta_ctrl serve's resident controller (app-only)
  endif()
endif()
if(LINDELTA_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(LINDELTA_BUILD_TESTS OR LINDELTA_BUILD_BENCH)
  add_subdirectory(tests/support)  # shared by tests/ and bench/
endif()
if(LINDELTA_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(LINDELTA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LINDELTA_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
if(LINDELTA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Install: find_package(lindelta [COMPONENTS model trajectory ...]) loads only
# the components asked for (and those they need), each with its own packages.
include(CMakePackageConfigHelpers)
install(DIRECTORY include/lindelta DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(_deps "")
foreach(c ${LINDELTA_COMPONENTS})
  string(APPEND _deps "set(_lindelta_${c}_components \"${LINDELTA_${c}_COMPONENTS}\")\n")
  string(APPEND _deps "set(_lindelta_${c}_packages \"${LINDELTA_${c}_PACKAGES}\")\n")
endforeach()
set(LINDELTA_COMPONENT_DEPENDENCIES "${_deps}")
configure_package_config_file(cmake/lindeltaConfig.cmake.in
  ${PROJECT_BINARY_DIR}/lindeltaConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lindelta)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lindeltaConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/lindeltaConfig.cmake ${PROJECT_BINARY_DIR}/lindeltaConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lindelta)
lindelta_install_ruckig()
