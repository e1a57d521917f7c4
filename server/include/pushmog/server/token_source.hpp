// Where the bearer token comes from: a file (--token-file, PUSHMOG_TOKEN_FILE), which keeps it
// out of the process list and the environment of child processes, or PUSHMOG_TOKEN. There is
// no --token flag: a command line is visible to every user of the host.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

namespace pushmog::server {

// The token cannot be used: a file that cannot be read, an empty token, one with characters an
// Authorization header cannot carry, or two sources at once. what() names the source, never
// the token.
class TokenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The token of a file: its content without trailing whitespace (editors end files with a
// newline). Throws TokenError.
std::string read_token_file(const std::string& path);

// The token to require, from at most one of `token_file` and `token_env` (PUSHMOG_TOKEN's
// value); nullopt when neither is set, and the service is open. Throws TokenError.
std::optional<std::string> resolve_token(const std::optional<std::string>& token_file,
                                         const std::optional<std::string>& token_env);

}  // namespace pushmog::server
