// Check first: before a subcommand does any work, every file it will write
// may be written (new, a regular file, or a character device; never a FIFO or
// a folder), no two of them are the same file, and none is a file it reads.
// A clash is a command-line error (status 2) naming both files.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "lindelta/config/load.hpp"
#include "lindelta/io/distinct_files.hpp"

namespace lindelta_ctrl {

void check_outputs(const std::vector<lindelta::io::NamedFile>& outputs,
                   const std::vector<lindelta::io::NamedFile>& inputs);

// The files of a setup a command reads: the YAML, its URDF, a sim plant's YAML.
std::vector<lindelta::io::NamedFile> config_inputs(const lindelta::Setup& setup);

// run: --bus-log is none of the files of --out DIR (run.csv, report.*, torque.png)
// nor a file the run reads (the config, its URDF, --moves).
void check_run_files(const std::string& out_dir, const std::string& bus_log, const lindelta::Setup& setup,
                     const std::string& moves);

// "record: DIR/run.csv (N rows), DIR/report.txt, DIR/report.json": only the
// files that are there (a full disk may have stopped the reports).
std::string record_line(const std::string& out_dir, std::uint64_t rows);

}  // namespace lindelta_ctrl
