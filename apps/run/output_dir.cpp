#include "lindelta/run/output_dir.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <string_view>
#include <vector>

#include "lindelta/config/number_text.hpp"
#include "lindelta/io/write_error.hpp"
#include "lindelta/run/exit_status.hpp"

namespace lindelta::run {

namespace fs = std::filesystem;

namespace {

bool ours(const std::string& name) {
  return std::any_of(output_files.begin(), output_files.end(), [&](const char* f) { return name == f; });
}

std::string list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t k = 0; k < names.size() && k < 4; ++k) s += (k ? ", " : "") + quote_input(names[k]);
  if (names.size() > 4) s += fmt::format(" and {} more", names.size() - 4);
  return s;
}

}  // namespace

io::DirLock prepare_output_dir(const std::string& dir, bool force) {
  if (dir.empty()) throw StatusError(ExitStatus::Usage, "--out: empty: expected a folder");
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw StatusError(ExitStatus::Usage, fmt::format("--out {}: exists and is not a folder", quote_input(dir)));
  if (!fs::exists(st) && !fs::create_directories(dir, ec) && ec) throw io::WriteError(dir, ec.value());
  io::DirLock lock;
  try {
    lock = io::DirLock(dir);
  } catch (const io::DirInUse& e) {  // before anything in it is looked at or removed
    throw StatusError(ExitStatus::Usage, fmt::format("--out {}: another run is writing into it ({}): wait for it to end, "
                                                     "or choose another folder", quote_input(dir),
                                                     e.holder() ? fmt::format("pid {}", *e.holder()) : "pid unknown"));
  }
  std::vector<std::string> mine, other;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    (ours(name) && e.is_regular_file() ? mine : other).push_back(name);
  }
  if (ec) throw io::WriteError(dir, ec.value());
  std::sort(mine.begin(), mine.end());
  std::sort(other.begin(), other.end());
  if (!other.empty())
    throw StatusError(ExitStatus::Usage,
                      fmt::format("--out {}: holds files lindelta did not write ({}): choose an empty or new folder",
                                  quote_input(dir), list(other)));
  if (mine.empty()) return lock;
  if (!force)
    throw StatusError(ExitStatus::Usage,
                      fmt::format("--out {}: holds an earlier run's files ({}): add --force to replace them, or "
                                  "choose a new folder",
                                  quote_input(dir), list(mine)));
  for (const std::string& name : mine)
    if (!fs::remove(fs::path(dir) / name, ec) && ec) throw io::WriteError((fs::path(dir) / name).string(), ec.value());
  return lock;
}

}  // namespace lindelta::run
