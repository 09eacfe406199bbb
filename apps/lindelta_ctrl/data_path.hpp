// Where lindelta_ctrl's data files are: in the source tree for the binary of
// a build tree, else (installed) in DATADIR/lindelta/ beside the binary's bin/.
#pragma once
#include <filesystem>
#include <string_view>

namespace lindelta_ctrl {

// `in_source`: the path under the source tree; `installed`: the name under DATADIR/lindelta/.
std::filesystem::path data_path(std::string_view in_source, std::string_view installed);

}  // namespace lindelta_ctrl
