# Coverage feedback needs the loaders instrumented, not only the fuzz driver;
# whatever else links them in this build then needs the sanitizer runtimes.
target_compile_options(lindelta_config PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
target_link_options(lindelta_config INTERFACE $<BUILD_INTERFACE:-fsanitize=address,undefined>)
# Seeds: every bad-input fixture (with good.yaml, the shipped config) and the
# shipped files.
lindelta_add_fuzzer(fuzz_config_yaml SOURCES fuzz_yaml.cpp LIBS lindelta::config
  SECONDS 20 CORPUS ${PROJECT_SOURCE_DIR}/tests/config/bad)
target_compile_definitions(fuzz_config_yaml PRIVATE LINDELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lindelta_add_fuzzer(fuzz_config_urdf SOURCES fuzz_urdf.cpp LIBS lindelta::config
  SECONDS 20 CORPUS ${PROJECT_SOURCE_DIR}/config)
