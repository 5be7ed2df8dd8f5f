#pragma once
// The shared recordings outside the repository (../shared/external, found as
// HANDSHAPE_EXTERNAL_DIR by tests/unit/formats/CMakeLists.txt): a test that
// reads one skips, naming the file, where it is absent, so a checkout without
// them runs every other test and reports these as skipped, not failed.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace handshape::testing {

/// `relative` under the external directory `root` ("" when none was found:
/// then the path is "" too and the test skips).
inline std::string externalFile(const std::string& root, const std::string& relative) {
  return root.empty() ? std::string() : root + "/" + relative;
}

/// Why a test that needs the external file `path` cannot run, or "" when the
/// file is there.
inline std::string missingExternalFile(const std::string& path) {
  if (path.empty())
    return "no shared external data (set -DHANDSHAPE_EXTERNAL_DIR to shared/external)";
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) return {};
  return "no " + path +
         " (the shared external data; set -DHANDSHAPE_EXTERNAL_DIR to shared/external)";
}

}  // namespace handshape::testing

/// Skips the current test, with a message naming the file, when the shared
/// external file `path` is absent (GTEST_SKIP: use it in a test's body).
#define HANDSHAPE_SKIP_WITHOUT_EXTERNAL_FILE(path)                                               \
  do {                                                                                           \
    if (const std::string why_ = ::handshape::testing::missingExternalFile(path); !why_.empty()) \
      GTEST_SKIP() << why_;                                                                      \
  } while (false)
