// Several files that only make sense together (an identified setup's YAML,
// URDF and validation record) written as one: first checked (can the folder
// take them at all?), then each written into PATH.tmp, and only when all are
// whole renamed over their names. If anything fails, or commit() is never
// reached (an exception, a refusal), the temporary files are removed: nothing
// partial is left behind.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace lindelta::io {

// Throws WriteError naming `path` if its folder cannot take a new file: not
// writable (read-only file system, permissions) or no free block left. The
// folder is the nearest one that exists (a missing folder is created later).
void check_writable(const std::string& path);

class StagedFiles {
 public:
  StagedFiles() = default;
  ~StagedFiles();  // removes what was not committed
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;

  // Creates `dir` and its missing parents; those it created are removed
  // again (if still empty) when nothing is committed. Throws WriteError.
  void make_folder(const std::string& dir);
  // Registers `path` and returns the temporary name to write it under (PATH.tmp).
  std::string add(const std::string& path);
  // add(path) and writes `text` into it whole; throws WriteError naming `path`.
  void write(const std::string& path, std::string_view text);
  // Renames every temporary file over its name; throws WriteError naming the
  // file that could not be renamed (those not renamed yet are removed).
  void commit();
  void discard() noexcept;

 private:
  std::vector<std::string> paths_, folders_;
};

}  // namespace lindelta::io
