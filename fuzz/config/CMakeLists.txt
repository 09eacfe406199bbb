# Coverage feedback needs the loaders instrumented, not only the fuzz driver.
target_compile_options(lindelta_config PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
# Seeds: the shipped files (config/) and every bad-input fixture.
lindelta_add_fuzzer(fuzz_config_yaml SOURCES fuzz_yaml.cpp LIBS lindelta::config
  SECONDS 20 CORPUS ${PROJECT_SOURCE_DIR}/tests/config/bad)
target_compile_definitions(fuzz_config_yaml PRIVATE LINDELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lindelta_add_fuzzer(fuzz_config_urdf SOURCES fuzz_urdf.cpp LIBS lindelta::config
  SECONDS 20 CORPUS ${PROJECT_SOURCE_DIR}/config)
