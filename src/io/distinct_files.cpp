#include "lindelta/io/distinct_files.hpp"

#include <sys/stat.h>

#include <filesystem>

namespace lindelta::io {

namespace fs = std::filesystem;

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  std::error_code ea, eb;
  const fs::path ca = fs::weakly_canonical(fs::absolute(a, ea), ea), cb = fs::weakly_canonical(fs::absolute(b, eb), eb);
  if (ea || eb) return fs::absolute(a).lexically_normal() == fs::absolute(b).lexically_normal();
  return ca == cb;
}

namespace {

std::string named(const NamedFile& f) { return f.role + " " + f.path; }

}  // namespace

std::optional<std::string> file_clash(const std::vector<NamedFile>& outputs, const std::vector<NamedFile>& inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const NamedFile& o = outputs[i];
    for (const NamedFile& in : inputs)
      if (same_file(o.path, in.path) || same_file(o.path + ".tmp", in.path))
        return named(o) + " is the same file as " + named(in) + ", which it reads: writing it would destroy it";
    for (std::size_t j = i + 1; j < outputs.size(); ++j) {
      const NamedFile& p = outputs[j];
      if (same_file(o.path, p.path)) return named(p) + " is the same file as " + named(o) + ": one would replace the other";
      if (same_file(o.path + ".tmp", p.path) || same_file(o.path, p.path + ".tmp"))
        return named(p) + " and " + named(o) + " clash: one is the other's temporary file (NAME.tmp)";
    }
  }
  return std::nullopt;
}

}  // namespace lindelta::io
