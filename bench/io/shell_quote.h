#pragma once
// Quoting for the POSIX shell: the batch scripts stobench writes and the commands it runs through
// a shell take file names that may hold spaces or quotes.

#include <string>

namespace stobench {

/// text as one single-quoted shell word ('it'\''s' for it's).
inline std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace stobench
