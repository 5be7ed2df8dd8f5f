#pragma once
// Contracts: HANDSHAPE_ASSERT checks programmer errors (a wrong buffer size,
// an invalid index, a Result read the wrong way). It is on in every build
// type; a failing check calls the installed handler, which by default prints
// the location and aborts. Tests install a handler that throws, so a broken
// contract becomes a test failure (tests/support/test_main.cpp).

namespace handshape {

using AssertHandler = void (*)(const char* expression, const char* message, const char* file,
                               int line);

/// Replaces the handler and returns the previous one. Not thread-safe: set it
/// once at start-up.
AssertHandler setAssertHandler(AssertHandler handler);

namespace detail {
[[noreturn]] void assertFailed(const char* expression, const char* message, const char* file,
                               int line);
}  // namespace detail

}  // namespace handshape

#define HANDSHAPE_ASSERT(condition, message)                                        \
  do {                                                                              \
    if (!(condition)) [[unlikely]]                                                  \
      ::handshape::detail::assertFailed(#condition, (message), __FILE__, __LINE__); \
  } while (false)
