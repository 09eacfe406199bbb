// The shared secret that lets a client move the robot: read from a file the
// operator keeps private, presented in the WebSocket handshake as
// "Authorization: Bearer TOKEN" or, from a browser, "/rpc?token=TOKEN".
#pragma once
#include <string>
#include <string_view>

namespace lindelta::serve::detail {

// The token: the file's one line, at least 16 printable characters without
// spaces; the file must not be readable by group or others. ConfigError otherwise.
std::string read_token_file(const std::string& path);

enum class TokenCheck { absent, wrong, right };
// Compares in time independent of where the texts differ.
TokenCheck check_token(std::string_view expected, std::string_view authorization, std::string_view target);

std::string percent_decode(std::string_view text, bool& ok);  // "%2F" → "/"; ok false on a bad escape

}  // namespace lindelta::serve::detail
