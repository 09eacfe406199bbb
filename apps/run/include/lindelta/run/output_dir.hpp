// A run's output folder (`run --out DIR`): a run never writes beside an
// earlier run's files, so a report in DIR is always this run's. DIR must be
// new or empty; with force, the files lindelta writes there are removed first
// (and nothing else: a folder holding other files is refused even then).
// One run per folder: the folder is locked (io::DirLock) before it is looked
// at, for as long as the returned lock lives, so a second run into it, with
// or without force, is refused naming the first one's pid.
#pragma once
#include <array>
#include <string>

#include "lindelta/io/dir_lock.hpp"

namespace lindelta::run {

// What lindelta writes into DIR (and the temporary files it renames).
inline constexpr std::array<const char*, 8> output_files{
    "run.csv", "report.txt", "report.json", "torque.png", "report.txt.tmp", "report.json.tmp", "torque.png.tmp",
    "bus.log"};

// Creates DIR if needed and locks it; throws StatusError(Usage) if another
// process holds it or DIR is not empty (and force does not make it so), or
// io::WriteError if it cannot be created. Keep the lock for the run's life.
[[nodiscard]] io::DirLock prepare_output_dir(const std::string& dir, bool force);

}  // namespace lindelta::run
