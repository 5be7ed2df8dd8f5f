#include "handshape/core/assert.h"

#include <cstdio>
#include <cstdlib>

namespace handshape {
namespace {

void defaultAssertHandler(const char* expression, const char* message, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: assertion failed: %s (%s)\n", file, line, expression, message);
  std::abort();
}

AssertHandler g_assert_handler = defaultAssertHandler;

}  // namespace

AssertHandler setAssertHandler(AssertHandler handler) {
  AssertHandler previous = g_assert_handler;
  g_assert_handler = handler != nullptr ? handler : defaultAssertHandler;
  return previous;
}

namespace detail {
void assertFailed(const char* expression, const char* message, const char* file, int line) {
  g_assert_handler(expression, message, file, line);
  // A handler that returns (instead of throwing or aborting) cannot resume
  // the broken contract.
  std::abort();
}
}  // namespace detail

}  // namespace handshape
