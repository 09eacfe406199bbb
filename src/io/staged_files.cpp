#include "lindelta/io/staged_files.hpp"

#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>

#include "lindelta/io/line_writer.hpp"
#include "lindelta/io/write_error.hpp"

namespace lindelta::io {

namespace fs = std::filesystem;

void check_writable(const std::string& path) {
  fs::path dir = fs::absolute(fs::path(path)).parent_path();
  std::error_code ec;
  while (!dir.empty() && !fs::exists(dir, ec) && dir != dir.root_path()) dir = dir.parent_path();
  if (::access(dir.c_str(), W_OK) != 0) throw WriteError(path, errno);
  struct statvfs vfs {};
  if (::statvfs(dir.c_str(), &vfs) == 0 && (vfs.f_bavail == 0 || vfs.f_favail == 0)) throw WriteError(path, ENOSPC);
}

StagedFiles::~StagedFiles() { discard(); }

void StagedFiles::make_folder(const std::string& dir) {
  std::vector<std::string> missing;
  std::error_code ec;
  for (fs::path p = fs::absolute(dir); !p.empty() && !fs::exists(p, ec) && p != p.root_path(); p = p.parent_path())
    missing.push_back(p.string());
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (!fs::create_directory(*it, ec) && ec) throw WriteError(dir, ec.value());
    folders_.push_back(*it);
  }
}

std::string StagedFiles::add(const std::string& path) {
  paths_.push_back(path);
  return path + ".tmp";
}

void StagedFiles::write(const std::string& path, std::string_view text) {
  const std::string tmp = add(path);
  try {
    LineWriter w(tmp, text.size() + 1);
    if (!(w.append(text) && w.close())) throw WriteError(path, w.error_number());
  } catch (const WriteError& e) {
    if (e.path() == path) throw;
    throw WriteError(path, e.error_number(), e.reason());
  }
}

void StagedFiles::commit() {
  for (std::size_t k = 0; k < paths_.size(); ++k) {
    const std::string& p = paths_[k];
    if (std::rename((p + ".tmp").c_str(), p.c_str()) != 0) {
      const int e = errno;
      paths_.erase(paths_.begin(), paths_.begin() + static_cast<std::ptrdiff_t>(k));
      discard();
      throw WriteError(p, e);
    }
  }
  paths_.clear();
  folders_.clear();
}

void StagedFiles::discard() noexcept {
  for (const std::string& p : paths_) std::remove((p + ".tmp").c_str());
  paths_.clear();
  for (auto it = folders_.rbegin(); it != folders_.rend(); ++it) ::rmdir(it->c_str());  // only if empty
  folders_.clear();
}

}  // namespace lindelta::io
