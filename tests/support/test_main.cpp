// Test main: a broken HANDSHAPE_ASSERT contract throws, so it fails the test
// that broke it (and death-free tests can assert that it fires).
#include "handshape/core/assert.h"

#include <gtest/gtest.h>

#include "support/contract_violation.h"
#include <stdexcept>
#include <string>

namespace {
void throwingAssertHandler(const char* expression, const char* message, const char* file,
                           int line) {
  throw handshape::testing::ContractViolation(std::string(file) + ":" + std::to_string(line) +
                                              ": " + expression + " (" + message + ")");
}
}  // namespace

int main(int argc, char** argv) {
  handshape::setAssertHandler(throwingAssertHandler);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
