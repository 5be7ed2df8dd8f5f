#pragma once
// Small helpers every command of the CLI shares, written once so that the
// commands word the same thing the same way (docs/architecture.md, "Where to
// change a rule").

#include <string>

namespace handshape::cli {

/// A path as an error message names it: "-" (standard input, docs/cli.md) is
/// "<stdin>", any other path itself.
inline std::string displayName(const std::string& path) { return path == "-" ? "<stdin>" : path; }

}  // namespace handshape::cli
