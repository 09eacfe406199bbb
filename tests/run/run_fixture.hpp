// Shared set-up for the full-run tests: the shipped config, unpaced, no RT.
#pragma once
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "lindelta/run/run.hpp"
#ifdef LINDELTA_TEST_PINOCCHIO_ENGINE
#include "lindelta/sim/pinocchio_plant.hpp"
#endif

namespace lindelta::test {

// The shipped setup; in a binary built with LINDELTA_TEST_PINOCCHIO_ENGINE
// (e.g. test_fault_matrix_pinocchio) its simulated robot is Pinocchio's.
inline Setup shipped_setup() {
  Setup s = load_setup(std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml");
#ifdef LINDELTA_TEST_PINOCCHIO_ENGINE
  sim::use_pinocchio_engine();
  s.config.sim.engine = sim::Engine::Pinocchio;
#endif
  return s;
}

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
