// No two files of one command are the same file: an output never replaces
// another output of the same command (nor its temporary PATH.tmp), nor one of
// the files the command reads. "The same" is decided by the file system where
// the files exist (same device and inode: a hard link or a symlink is caught)
// and by the normalised absolute path where they do not yet.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace lindelta::io {

struct NamedFile {
  std::string role;  // how the user named it: "--out", "--scaling's plot", "the config"
  std::string path;
};

bool same_file(const std::string& a, const std::string& b);

// The first clash, in words: "--scaling x.csv is the same file as --out x.csv";
// nullopt if every output is distinct from every other output (and its
// PATH.tmp) and from every input.
std::optional<std::string> file_clash(const std::vector<NamedFile>& outputs, const std::vector<NamedFile>& inputs);

}  // namespace lindelta::io
