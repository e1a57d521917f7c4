#include "pushmog/server/token_source.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace pushmog::server {
namespace {

// Visible ASCII, which a header value carries without quoting (token68 of RFC 9110, section
// 11.2, is a subset); a space would end the credentials.
void check_token(const std::string& token, const std::string& source) {
  if (token.empty()) throw TokenError(source + " holds no token (it is empty)");
  const bool visible = std::all_of(token.begin(), token.end(), [](char c) { return c >= 0x21 && c <= 0x7e; });
  if (!visible) throw TokenError(source + " holds a token with spaces or bytes outside visible ASCII");
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

}  // namespace

std::string read_token_file(const std::string& path) {
  if (path.empty()) throw TokenError("the token file (--token-file or PUSHMOG_TOKEN_FILE) is set to an empty path");
  // stdio rather than a stream: a directory or an unreadable file fails with an errno to name.
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  const auto unreadable = [&path] {
    return TokenError("cannot read the token file " + path + ": " + std::strerror(errno));
  };
  if (!file) throw unreadable();
  std::string token;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) token.append(buffer, n);
  if (std::ferror(file.get())) throw unreadable();
  token.erase(std::find_if_not(token.rbegin(), token.rend(), is_space).base(), token.end());
  check_token(token, "the token file " + path);
  return token;
}

std::optional<std::string> resolve_token(const std::optional<std::string>& token_file,
                                         const std::optional<std::string>& token_env) {
  if (token_file && token_env) {
    throw TokenError("both a token file (--token-file or PUSHMOG_TOKEN_FILE) and PUSHMOG_TOKEN are set: set one");
  }
  if (token_file) return read_token_file(*token_file);
  if (token_env) check_token(*token_env, "PUSHMOG_TOKEN");
  return token_env;
}

}  // namespace pushmog::server
