// Running a helper program (the plot script) without a shell: posix_spawnp
// with an argument vector, so a quote or a `;` in a folder name is only a
// character of that argument, never a command.
#pragma once
#include <atomic>
#include <string>
#include <vector>

namespace lindelta::io {

struct ProgramResult {
  bool started = false;  // false: argv[0] could not be run (errno in error_number)
  int error_number = 0;
  int exit_code = -1;    // the program's exit status; -1 if a signal ended it
  int signal = 0;
  bool cancelled = false;  // `cancel` was set: the program was told to end (SIGTERM, then SIGKILL)
};

// Runs argv[0] (searched on PATH unless it holds a '/') with argv, waits for it.
// With `cancel`, it is watched while waiting: once set (by a signal handler),
// the program gets SIGTERM, and SIGKILL if it has not ended 2 s later; no child
// outlives the caller's stop.
ProgramResult run_program(const std::vector<std::string>& argv, const std::atomic<bool>* cancel = nullptr);

}  // namespace lindelta::io
