#pragma once
// Runs a command line in a shell for the command-line tests: its exit code and its output
// (stdout and stderr together).

#include <string>

#include "bench/io/shell_quote.h"

namespace stobench::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;
};

CommandResult run_command(const std::string& command_line);

/// Quotes a string for the shell.
using stobench::shell_quote;

}  // namespace stobench::testing
