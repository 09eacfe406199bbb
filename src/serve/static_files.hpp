// What GET serves: files under one folder, never outside it.
#pragma once
#include <filesystem>
#include <optional>
#include <string_view>

namespace lindelta::serve::detail {

// The regular file `target` ("/", "/js/app.js?v=2") names under `root`
// ("/" and folders mean their index.html), or nothing (404): a target with a
// ".." or "." segment, a backslash, a NUL or a bad %-escape, or one that
// leaves `root` through a symbolic link, names nothing.
std::optional<std::filesystem::path> static_file(const std::filesystem::path& root, std::string_view target);

std::string_view content_type(const std::filesystem::path& file);  // by extension; application/octet-stream

}  // namespace lindelta::serve::detail
