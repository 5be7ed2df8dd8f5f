#pragma once
// Runs a shell command for CLI tests and captures its exit code and output.
#include <string>

namespace handshape::testing {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `command` through /bin/sh with `input` on standard input.
CommandResult runCommand(const std::string& command, const std::string& input = "");

/// Single-quotes a string for /bin/sh.
std::string shellQuote(const std::string& s);

}  // namespace handshape::testing
