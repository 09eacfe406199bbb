#include "data_path.hpp"

#include <system_error>

namespace lindelta_ctrl {

namespace fs = std::filesystem;

// LINDELTA_SOURCE_DIR, LINDELTA_BUILD_EXE_DIR and LINDELTA_DATA_FROM_BIN are set at configure time.
fs::path data_path(std::string_view in_source, std::string_view installed) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && fs::equivalent(exe.parent_path(), LINDELTA_BUILD_EXE_DIR, ec)) return fs::path(LINDELTA_SOURCE_DIR) / in_source;
  return (exe.parent_path() / LINDELTA_DATA_FROM_BIN / installed).lexically_normal();
}

}  // namespace lindelta_ctrl
