// Shared set-up for the full-run tests: the shipped config, unpaced, no RT.
#pragma once
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "lindelta/run/run.hpp"

namespace lindelta::test {

inline Setup shipped_setup() { return load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml"); }

inline run::RunOptions fast_options(const std::string& trajectory, DriveMode mode, const std::string& tag) {
  run::RunOptions o;
  o.trajectory = trajectory;
  o.mode = mode;
  o.pace = false;
  o.realtime = false;
  o.hooks.keep_rows = true;  // the tests compare run.csv with the rows
  o.out_dir = (std::filesystem::temp_directory_path() / ("lindelta-test-" + tag + "-" + std::to_string(::getpid()))).string();
  return o;
}

}  // namespace lindelta::test
